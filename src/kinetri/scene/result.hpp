// Result<T>: either a value or a SceneError (file, JSON path, message). Readers return it
// instead of throwing so that every caller has to look at the error.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace kinetri::scene {

struct SceneError {
  std::string file;     // as given by the caller
  std::string path;     // JSON path such as discs[17].r; empty for file-level errors
  std::string message;
  /// "FILE: PATH: MESSAGE" (PATH omitted when empty).
  std::string format() const {
    std::string s = file;
    if (!path.empty()) s += ": " + path;
    return s + ": " + message;
  }
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(SceneError error) : v_(std::move(error)) {}
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return std::get<0>(v_); }
  T& value() & { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  const SceneError& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, SceneError> v_;
};

}  // namespace kinetri::scene
