// libFuzzer harness for the scene parser: any bytes, as a scene file's text, must give a Scene or a
// SceneError, never a crash, a hang, another exception or a sanitizer report. Overrides are fuzzed too:
// the first line of the input, when it starts with "#set ", is split into --set strings at ';'.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  if (text.rfind("#set ", 0) == 0) {
    const auto nl = text.find('\n');
    const std::string line = text.substr(5, nl == std::string::npos ? std::string::npos : nl - 5);
    std::size_t start = 0;
    while (start <= line.size()) {
      const auto end = line.find(';', start);
      overrides.push_back(line.substr(start, end == std::string::npos ? std::string::npos : end - start));
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  try {
    // A path in a folder that does not exist: specimen files named by the input resolve nowhere.
    (void)rockdem::parse_scene(text, "/nonexistent-fuzz-dir/fuzz.toml", overrides);
  } catch (const rockdem::SceneError&) {
    // Expected for malformed input.
  }
  return 0;
}
