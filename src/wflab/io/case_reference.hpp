#pragma once
/// @file The case file's reference (docs/cases.md), generated from the schema the reader uses
/// (io/case_schema.cpp) so it cannot drift: `wflab reference cases` prints it, and
/// scripts/make_reference_docs.py --check (a ctest) fails when docs/cases.md is stale.
#include <string>

namespace wflab::io {

/// Every key of a case file with its type, unit, default, allowed range and meaning, as Markdown.
[[nodiscard]] std::string case_reference_markdown();

}  // namespace wflab::io
