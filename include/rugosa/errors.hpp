#pragma once
/// \file errors.hpp
/// Typed exceptions thrown at rugosa's public entry points. Internal invariants use assert.

#include <stdexcept>
#include <string>

namespace rugosa {

/// Base class of every exception rugosa throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file that cannot be read as a mesh (or label file): it names the file, the place and the problem.
/// `what()` is one line: "FILE: line 12: problem" or "FILE: byte 84: problem" (or "FILE: problem").
class InputError : public Error {
 public:
  /// \param file path as given by the user; \param location "line N", "byte N" or empty; \param problem what is wrong.
  InputError(std::string file, std::string location, std::string problem);
  const std::string& file() const noexcept { return file_; }
  const std::string& location() const noexcept { return location_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_, location_, problem_;
};

/// A mesh that is well formed but unfit for the requested operation (non-manifold, not semi-regular, ...).
class MeshError : public Error {
 public:
  using Error::Error;
};

/// A mesh that is not a manifold triangle mesh: `what()` is "SOURCE: not a manifold triangle mesh: PROBLEM".
/// `repairable()` tells whether repair() can fix it (non-manifold edges or vertices, degenerate or duplicate
/// faces), as opposed to bad indices or coordinates.
class NotManifold : public MeshError {
 public:
  NotManifold(std::string source, const std::string& problem, bool repairable);
  const std::string& source() const noexcept { return source_; }
  bool repairable() const noexcept { return repairable_; }

 private:
  std::string source_;
  bool repairable_;
};

/// A mesh with no subdivision level where the operation needs one (it is not semi-regular); `what()` says why.
class NotSemiRegular : public MeshError {
 public:
  using MeshError::MeshError;
};

/// A caller passed an argument outside the documented domain (an unknown option value, a negative level, ...).
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Writing an output failed (disk full, permission denied); no partial output is left behind.
class OutputError : public Error {
 public:
  using Error::Error;
};

}  // namespace rugosa
