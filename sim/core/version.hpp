#pragma once
//! \brief The code version stamped into every output file (generated at build time), and the engine's.
namespace flatchute {
const char* code_commit();
bool code_dirty();
const char* build_flags();
const char* compiler_id();

//! The engine version: what the bytes of a run's results (its series, snapshots' and averages'
//! datasets, checkpoints' state) depend on. Raised by every change that alters any run's bytes, and
//! only by such a change (a new output attribute or file format is not one: format_version says those),
//! so that two builds of one engine version give the same results, and a run is replayed with a commit
//! of its own version (docs/reproducibility.md; make audit picks the commit). Logs written before it
//! was recorded are of version 1.
constexpr int engine_version = 1;
}  // namespace flatchute
