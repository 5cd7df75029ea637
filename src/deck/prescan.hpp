// A guard in front of toml++: Debian's toml++ 3.3.0 reaches __builtin_unreachable (undefined
// behaviour) when it tests some non-ASCII code points (U+00A1..U+0499, U+FAA6..U+FEFE) for
// whitespace (upstream issues marzer/tomlplusplus#190 and #295, fixed after 3.3). It does so
// for characters outside strings and comments (never valid TOML; its value scanner reads up to
// 128 characters ahead, quotes or not) and for the first character after a line-ending
// backslash in a multi-line basic string. So a deck is parsed in two steps:
//   1. parse ascii_placeholder(text): every non-ASCII byte replaced by '~', which TOML allows
//      only inside strings and comments, so this parse fails exactly when a non-ASCII byte
//      stands anywhere else -- and it never sees a non-ASCII byte;
//   2. the text is now known to be valid TOML, where a simple lexer is exact:
//      unsafe_non_ascii() finds a non-ASCII character after a line-ending backslash;
//   3. only then parse the real text.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace sheardem::deck {

inline constexpr char kPlaceholder = '~';
// Bytes >= 0x80 -> kPlaceholder, except a leading byte-order mark.
std::string ascii_placeholder(std::string_view text);

// Byte offset of the first non-ASCII byte outside strings and comments, or right after a
// line-ending backslash in a multi-line basic string. Exact for valid TOML only (step 2).
std::optional<std::size_t> unsafe_non_ascii(std::string_view text);

}  // namespace sheardem::deck
