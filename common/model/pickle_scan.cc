#include "model/pickle_scan.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace gp {
namespace {

uint64_t little_endian(const unsigned char* p, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// Opcodes by the argument that follows them (pickletools' names in order).
const char kFixed1[] = "K\x80hq\x82";     // BININT1 PROTO BINGET BINPUT EXT1
const char kFixed2[] = "M\x83";           // BININT2 EXT2
const char kFixed4[] = "Jjr\x84";         // BININT LONG_BINGET LONG_BINPUT EXT4
const char kFixed8[] = "G\x95";           // BINFLOAT FRAME
const char kCounted1[] = "\x8aUC\x8c";    // LONG1 SHORT_BINSTRING SHORT_BINBYTES SHORT_BINUNICODE
const char kCounted4[] = "TBX\x8b";       // BINSTRING BINBYTES BINUNICODE LONG4
const char kCounted8[] = "\x8d\x8e\x96";  // BINUNICODE8 BINBYTES8 BYTEARRAY8
const char kLine[] = "ILFSVgpP";          // INT LONG FLOAT STRING UNICODE GET PUT PERSID

bool in(const char* set, unsigned char op) {
  return op != 0 && std::strchr(set, static_cast<char>(op)) != nullptr;
}

std::string where(unsigned char op, size_t at) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "pickle opcode 0x%02x at offset %zu", op, at);
  return buf;
}

}  // namespace

void check_pickle(const char* data, size_t size) {
  const auto* p = reinterpret_cast<const unsigned char*>(data);
  size_t i = 0, opcodes = 0;
  while (i < size) {
    const unsigned char op = p[i];
    const size_t at = i++;
    ++opcodes;
    const size_t left = size - i;
    // Bytes of a fixed-size argument, or of the length of a counted one.
    const int fixed = in(kFixed1, op)   ? 1
                      : in(kFixed2, op) ? 2
                      : in(kFixed4, op) ? 4
                      : in(kFixed8, op) ? 8
                                        : 0;
    const int counted = in(kCounted1, op) ? 1 : in(kCounted4, op) ? 4 : in(kCounted8, op) ? 8 : 0;
    const bool line = in(kLine, op), two_lines = op == 'c' || op == 'i';  // GLOBAL, INST
    const bool memo = op == 'q' || op == 'r';                             // BINPUT, LONG_BINPUT
    if (op == '.') return;                                                // STOP
    if (fixed || counted) {
      const int n = fixed ? fixed : counted;
      if (left < static_cast<size_t>(n))
        throw PickleError(where(op, at) + ": its argument runs past the end");
      const uint64_t v = little_endian(p + i, n);
      i += static_cast<size_t>(n);
      if (memo && v > opcodes)
        throw PickleError(where(op, at) + ": memo index " + std::to_string(v) +
                          " beyond the opcodes so far");
      if (counted) {
        if (v > size - i)
          throw PickleError(where(op, at) + ": declares " + std::to_string(v) + " bytes, " +
                            std::to_string(size - i) + " left");
        i += static_cast<size_t>(v);
      }
    } else if (line || two_lines) {
      for (int lines = two_lines ? 2 : 1; lines > 0; --lines) {
        const void* nl = std::memchr(p + i, '\n', size - i);
        if (nl == nullptr) throw PickleError(where(op, at) + ": its line never ends");
        i = static_cast<size_t>(static_cast<const unsigned char*>(nl) - p) + 1;
      }
    }
  }
  throw PickleError("pickle ends without its STOP opcode");
}

}  // namespace gp
