// Task-structure files from outside: schema, terms, then check_task_structure.
#include "schemas/json_io.hpp"
#include "schemas/task_io.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace situate;
  auto j = parse_json_text(fuzz::as_text(data, size), "fuzz.task.json");
  if (!j) {
    fuzz::check_error(j.error());
    return 0;
  }
  const auto t = parse_task_structure(*j, "fuzz.task.json");
  if (!t) fuzz::check_error(t.error());
  return 0;
}
