#pragma once
// Small JSON text helpers for the dashboard's messages (flat objects and number arrays).

#include <string>
#include <string_view>

namespace myofem::dashboard {

/// Appends `s` as a JSON string literal (quotes, escapes, control characters as \u00XX).
void append_json_string(std::string& out, std::string_view s);
/// Appends a number with 9 significant digits (float32 exact, double to 1e-9 relative);
/// non-finite values become null, which JSON has and the page shows as a gap.
void append_json_number(std::string& out, double v);

}  // namespace myofem::dashboard
