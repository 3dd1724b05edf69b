// The YAML that handar lets OpenCV's FileStorage reader see. OpenCV 4.6's YAML parser loops
// for ever on some malformed files (libFuzzer found five forms: a root collection that ends
// before the end of the file leaves it waiting for a "---" that never comes), so every
// FileStorage file is first checked against a strict grammar of the subset that OpenCV's
// own writer emits and that handar's files use:
//
//   file      := "%YAML:1.0" (or "%YAML 1.x") NL ["---" NL] map(0)       one document
//   map(n)    := (key ":" value)+, each at indent n, keys distinct
//   seq(n)    := ("-" value)+, each at indent n
//   value     := scalar | flow | "!!opencv-matrix" (or -nd-, -sparse-) with map(m > n) below
//              | nothing, with map(m), seq(m) or flow alone on the lines below (m > n)
//   flow      := "[" [item ("," item)*] "]" | "{" [key ":" item ("," key ":" item)*] "}"
//              (may span lines indented at least n + 2; nested at most 8 deep)
//   scalar    := number | "double-quoted string" (\" \\ \' \n \r \t; OpenCV misreads \xHH) | plain
//   word(s) key       := [A-Za-z_][A-Za-z0-9_ -]*     (as OpenCV's writer allows)
//
// plus blank lines and comment lines ("#" ... at any indent, or after a value). Numbers
// are decimal (ints without a leading zero and within int range, reals within double
// range, .nan, .inf); plain strings start with a letter, '_', '/', '~', "./" or "../" and
// hold no ':', '#', quotes or brackets. A UTF-8 byte-order mark, tabs and other control
// characters, lines over 4096 bytes and block nesting deeper than 32 levels are refused.
#pragma once

#include <string>
#include <string_view>

namespace handar {

// InputError "<origin>: line N: <what is wrong>" when `text` is not in the subset above.
void CheckFileStorageYaml(std::string_view text, const std::string& origin);

}  // namespace handar
