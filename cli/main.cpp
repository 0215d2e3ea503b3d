// rugosa: command-line entry. Library exceptions are caught here only.
// Exit codes: 0 success, 2 bad input or usage (one line on stderr), 3 a remeshing that misses its targets with
// --strict, 1 internal error.

#include "commands.hpp"
#include "remesh_report.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/io.hpp>
#include <rugosa/platform.hpp>

#include <cstdio>
#include <filesystem>
#include <fmt/format.h>

int main(int argc, char** argv) {
  rugosa::tune_memory(argv);
  rugosa::remove_scratch_on_interrupt();
  CLI::App app{"rugosa: multiresolution roughness analysis and segmentation of semi-regular triangle meshes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rugosa 0.1.0");
  rugosa::cli::add_info_command(app);
  rugosa::cli::add_check_command(app);
  rugosa::cli::add_convert_command(app);
  rugosa::cli::add_example_command(app);
  rugosa::cli::add_roughen_command(app);
  rugosa::cli::add_coarsen_command(app);
  rugosa::cli::add_analyze_command(app);
  rugosa::cli::add_synthesize_command(app);
  rugosa::cli::add_filter_command(app);
  rugosa::cli::add_roughness_command(app);
  rugosa::cli::add_segment_command(app);
  rugosa::cli::add_compare_command(app);
  rugosa::cli::add_report_command(app);
  rugosa::cli::add_remesh_command(app);
  rugosa::cli::add_repair_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const rugosa::NotManifold& e) {  // offers the way in
    std::error_code ec;
    const bool file = !e.source().empty() && std::filesystem::is_regular_file(e.source(), ec);
    fmt::print(stderr, "rugosa: error: {}{}\n", e.what(),
               e.repairable() && file ? fmt::format("; `rugosa repair {} -o FIXED.ply` can fix it", e.source()) : "");
    return 2;
  } catch (const rugosa::Error& e) {  // InputError, MeshError, OutputError: the user's file or folder
    fmt::print(stderr, "rugosa: error: {}\n", e.what());
    return 2;
  } catch (const rugosa::InvalidArgument& e) {
    fmt::print(stderr, "rugosa: error: {}\n", e.what());
    return 2;
  } catch (const rugosa::cli::TargetsMissed& e) {
    fmt::print(stderr, "rugosa: error: {}\n", e.what());
    return 3;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "rugosa: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "rugosa: internal error: {}\n", e.what());
    return 1;
  }
  return 0;
}
