// The command handler: a command's fields as they come off the wire, against a muscle whose
// stream labels come from the input too. The verdict must be total (no exception, no crash)
// and consistent: an accepted command has a finite value in its kind's range.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_input.hpp"
#include "msgs/topics.hpp"
#include "myofemd/command_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  myofem::fuzz::ByteReader in(data, size);
  myofem::daemon::CommandScope scope{"muscle", "emg0", in.take<uint8_t>() % 8, {}};
  for (int n = in.take<uint8_t>() % 8; n > 0; --n)
    scope.labels.push_back(in.text(in.take<uint8_t>() % 16));
  const int kind = in.take<int32_t>();
  const double value = in.take<double>();
  const bool has_channel = in.take<uint8_t>() & 1;
  const std::string channel = in.text(64);
  const myofem::daemon::CommandRequest c{kind, value, has_channel ? channel.c_str() : nullptr};
  const std::string why = myofem::daemon::command_refusal(c, scope);
  const bool accepted = why.empty();
  const bool in_range =
      kind >= myofem_msg_dds__RESET && kind <= myofem_msg_dds__ACTIVATION_OVERRIDE;
  if (accepted &&
      (!in_range || !std::isfinite(value) || (kind == myofem_msg_dds__SET_MVC && !(value > 0)) ||
       (kind == myofem_msg_dds__ACTIVATION_OVERRIDE && value > 1))) {
    std::fprintf(stderr, "fuzz: accepted kind %d value %g\n", kind, value);
    std::abort();
  }
  return 0;
}
