// Random corruptions of an input file, for tests that hvio's readers reject any damaged input
// with an InputError naming a file (never another exception, a crash or a hang). The
// mutations are those a hand-edited or truncated file shows: bytes flipped, deleted or
// inserted (biased to the characters that matter to CSV, YAML and numbers), lines duplicated,
// dropped or swapped, and truncation. Seeded, so a failing case can be replayed; the
// environment variable HVIO_MUTANTS sets the number of mutants per file for a longer search
// (e.g. in the sanitizer build: cmake -DHVIO_SANITIZE=address,undefined).
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "test_utils.h"

namespace hvio::test {

inline std::string mutate(std::string text, uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto pick = [&rng](size_t n) { return n == 0 ? size_t{0} : static_cast<size_t>(rng() % n); };
  static const char kChars[] = ",.-+eE0123456789\n\r#: []{}\"'\t xnaif\0";
  const std::string kSignificant(kChars, sizeof(kChars) - 1);
  auto lineStart = [&text](size_t pos) {
    const size_t nl = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
    return nl == std::string::npos ? size_t{0} : nl + 1;
  };
  auto lineEnd = [&text](size_t pos) {
    const size_t nl = text.find('\n', pos);
    return nl == std::string::npos ? text.size() : nl + 1;
  };
  const int edits = 1 + static_cast<int>(pick(4));
  // Every edit picks pos in [0, size]: erase, insert and resize accept the end.
  for (int k = 0; k < edits; ++k) {
    const size_t pos = pick(text.size() + 1);
    switch (pick(8)) {
      case 0:  // flip a bit
        if (pos < text.size()) text[pos] = static_cast<char>(text[pos] ^ (1 << pick(8)));
        break;
      case 1:  // delete a run of bytes
        text.erase(pos, 1 + pick(8));
        break;
      case 2:  // insert a significant character
        text.insert(pos, 1, kSignificant[pick(kSignificant.size())]);
        break;
      case 3:  // overwrite with a significant character
        if (pos < text.size()) text[pos] = kSignificant[pick(kSignificant.size())];
        break;
      case 4: {  // duplicate a line
        const size_t b = lineStart(pos);
        const std::string line = text.substr(b, lineEnd(b) - b);
        text.insert(b, line);
        break;
      }
      case 5: {  // drop a line
        const size_t b = lineStart(pos);
        text.erase(b, lineEnd(b) - b);
        break;
      }
      case 6: {  // swap a line with the next one
        const size_t b = lineStart(pos);
        const size_t m = lineEnd(b);
        const size_t e = lineEnd(m);
        text = text.substr(0, b) + text.substr(m, e - m) + text.substr(b, m - b) + text.substr(e);
        break;
      }
      default:  // truncate
        text.resize(pos);
        break;
    }
  }
  return text;
}

struct MutationOutcome {
  int read = 0;
  int rejected = 0;
};

// Mutants per file: HVIO_MUTANTS, else default_count.
inline int mutantCount(int default_count) {
  const char* env = std::getenv("HVIO_MUTANTS");
  const int count = env != nullptr ? std::atoi(env) : 0;
  return count > 0 ? count : default_count;
}

// Runs consume() on mutantCount(default_count) corruptions of the file at path (restored
// afterwards); any exception but an InputError with a file name fails the test.
template <typename Consume>
MutationOutcome mutateAndConsume(const std::string& path, uint64_t seed, int default_count,
                                 Consume consume) {
  const std::string original = readText(path);
  MutationOutcome outcome;
  const int count = mutantCount(default_count);
  for (int k = 0; k < count; ++k) {
    const uint64_t mutant_seed = seed * 1'000'000 + static_cast<uint64_t>(k);
    writeText(path, mutate(original, mutant_seed));
    try {
      consume();
      ++outcome.read;
    } catch (const InputError& e) {
      EXPECT_FALSE(e.file().empty()) << path << " mutant " << mutant_seed << ": " << e.what();
      ++outcome.rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << path << " mutant " << mutant_seed << ": not an InputError: " << e.what();
    }
  }
  writeText(path, original);
  std::printf("%s: %d mutants read, %d rejected\n", path.c_str(), outcome.read, outcome.rejected);
  return outcome;
}

}  // namespace hvio::test
