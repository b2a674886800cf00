// libFuzzer target: the trace CSV reader of `jtf ident` (the columns of a disturbance run, then
// identify's validation and, when the run passes it, the identification). See
// fuzz_csv_readers.hpp.
#include "fuzz/fuzz_csv_readers.hpp"
#include "tools/ident/ident.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz_csv(data, size, [](const jtf::tools::CsvTable& table) {
    const jtf::tools::ident::RunSeries run = jtf::tools::ident::run_series_from_csv(table);
    jtf::tools::ident::identify(run, run, {});
  });
}
