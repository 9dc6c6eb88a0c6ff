#pragma once
//! \brief The code version stamped into every output file (generated at build time).
namespace flatchute {
const char* code_commit();
bool code_dirty();
const char* build_flags();
const char* compiler_id();
}  // namespace flatchute
