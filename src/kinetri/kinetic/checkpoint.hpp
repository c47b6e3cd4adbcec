// Checkpoints: the complete state of an Engine<T> as bytes, and the file that carries it
// (docs/checkpoints.md has the format). A resumed engine continues bit for bit as the
// uninterrupted one would: every member that changes during a run is stored verbatim
// (numbers exactly, the schedule event by event, the triangulation's arrays), and what
// the constructor derives from the configuration (radii, masses, laws, wall motions) is
// rebuilt by constructing the engine from the same configuration. Recomputing the
// schedule instead would not do: recheck bounds and event times depend on when each
// certificate was solved.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "kinetri/kinetic/engine.hpp"

namespace kinetri::kinetic {

/// A checkpoint that cannot be read or does not fit: the message names the problem (the
/// caller adds the file).
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// FNV-1a, 64 bits, over the bytes (the checkpoint's checksum and summary.json's state_hash).
std::uint64_t fnv1a64(std::string_view bytes);

/// The engine's state (everything a run changes) as bytes. Exact for every number type:
/// IEEE types as their bits, MPFR values as their precision and exact hex digits.
/// Throws CheckpointError if the engine holds what the format cannot carry.
template <class T>
std::string save_engine_state(const Engine<T>& engine);

/// Overwrites the state of `engine`, freshly constructed from the configuration the
/// saved engine was constructed from, with `state`. Throws CheckpointError when the bytes
/// do not fit the engine (other number type or precision, other disc count or
/// triangulation size, malformed content); `engine` is then unusable.
template <class T>
void restore_engine_state(Engine<T>& engine, std::string_view state);

/// The checkpoint file: magic "KTRICKPT", format version, number type, a JSON header
/// (what the caller needs to resume: the CLI's settings and counters), the engine state,
/// and an FNV-1a-64 checksum of everything before it.
inline constexpr std::uint32_t kCheckpointVersion = 2;  // 2: the torus corner cells

struct CheckpointContent {
  std::string number;  // NumberTraits<T>::name(), e.g. "double", "mpfr-256"
  std::string header;  // JSON text
  std::string state;   // save_engine_state
};

std::string encode_checkpoint(const CheckpointContent& content);
/// Checks magic, version, length and checksum, then splits. Throws CheckpointError.
CheckpointContent decode_checkpoint(std::string_view bytes);

/// Engine<T>'s friend that reads and writes its private state (checkpoint.cpp).
template <class T>
struct CheckpointAccess {
  static std::string save(const Engine<T>& e);
  static void restore(Engine<T>& e, std::string_view state);
};

extern template std::string save_engine_state(const Engine<double>&);
extern template std::string save_engine_state(const Engine<long double>&);
extern template std::string save_engine_state(const Engine<number::Float128>&);
extern template std::string save_engine_state(const Engine<number::Mpfr>&);
extern template void restore_engine_state(Engine<double>&, std::string_view);
extern template void restore_engine_state(Engine<long double>&, std::string_view);
extern template void restore_engine_state(Engine<number::Float128>&, std::string_view);
extern template void restore_engine_state(Engine<number::Mpfr>&, std::string_view);

}  // namespace kinetri::kinetic
