#include <rugosa/errors.hpp>

namespace rugosa {
namespace {
std::string compose(const std::string& file, const std::string& location, const std::string& problem) {
  std::string s = file;
  if (!location.empty()) s += ": " + location;
  return s + ": " + problem;
}
}  // namespace

InputError::InputError(std::string file, std::string location, std::string problem)
    : Error(compose(file, location, problem)),
      file_(std::move(file)),
      location_(std::move(location)),
      problem_(std::move(problem)) {}

NotManifold::NotManifold(std::string source, const std::string& problem, bool repairable)
    : MeshError((source.empty() ? "" : source + ": ") + "not a manifold triangle mesh: " + problem),
      source_(std::move(source)),
      repairable_(repairable) {}

}  // namespace rugosa
