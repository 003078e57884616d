// The EMG CSV reader (myofemd simulate --emg, myofem-replay --emg, daemon emg.file).
#include "formats/emg_recording.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const myofem::fuzz::FuzzFile f(myofem::fuzz::as_text(data, size), "emg", ".csv");
  myofem::fuzz::expect_clean_refusal(f.path(), [&] { myofem::io::read_emg_csv(f.path()); });
  return 0;
}
