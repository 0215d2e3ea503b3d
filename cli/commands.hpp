#pragma once
// The CLI's subcommands. Each registers itself on the app and runs from the parsed settings.

#include <CLI/CLI.hpp>

namespace rugosa::cli {

void add_info_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_example_command(CLI::App& app);
void add_coarsen_command(CLI::App& app);
void add_analyze_command(CLI::App& app);
void add_synthesize_command(CLI::App& app);
void add_filter_command(CLI::App& app);
void add_roughness_command(CLI::App& app);
void add_segment_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_remesh_command(CLI::App& app);

}  // namespace rugosa::cli
