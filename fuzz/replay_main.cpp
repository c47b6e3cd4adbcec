// A command-line driver of the fuzz_triangulation_updates body in the gcc build, for batch
// replays of many inputs (fuzz/mutate_replay.py): reads file paths from stdin, one per line,
// and prints one line per input, "ok <path>" or "FAIL <path>\t<message>" (a failed check
// throws FuzzFailure here, as in the corpus replay test). "run <path>" is printed and flushed
// first, so a caller can tell which input a crash or hang belongs to. Not part of CMake: the
// script compiles it against a build's libraries (kinetri_core, kinetri_verify).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_triangulation_updates.cpp"

int main() {
  std::string path;
  while (std::getline(std::cin, path)) {
    if (path.empty()) continue;
    std::printf("run %s\n", path.c_str());
    std::fflush(stdout);
    std::ifstream in(path, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string what;
    try {
      kinetri::fuzz::kinetri_fuzz_triangulation_updates(bytes.data(), bytes.size());
    } catch (const kinetri::fuzz::FuzzFailure& e) {
      what = e.what();
    } catch (const std::exception& e) {
      what = std::string("exception: ") + e.what();
    }
    for (char& c : what)
      if (c == '\n' || c == '\t') c = ' ';
    if (what.empty()) std::printf("ok %s\n", path.c_str());
    else std::printf("FAIL %s\t%s\n", path.c_str(), what.c_str());
    std::fflush(stdout);
  }
}
