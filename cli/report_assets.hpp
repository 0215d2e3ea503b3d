#pragma once
// The report's page template and its bundled viewer script (three.js included), embedded at build time.

#include <string_view>

namespace rugosa::cli {

/// report/src/template.html, with the placeholders @TITLE@, @DATA@ and @SCRIPT@.
std::string_view report_template();
/// The viewer bundled by report/build.mjs; empty when rugosa was built without Node.js and report/node_modules.
std::string_view report_script();

}  // namespace rugosa::cli
