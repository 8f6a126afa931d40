// SPDX-License-Identifier: MIT
// --ipopt name=value (examples/common/ipopt_settings.hpp).
#include <cmath>
#include <common/ipopt_settings.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = collo_fuzz::text_of(data, size);
  collo_fuzz::refuse_only_with_collo_error(text, [](const std::string& t) {
    const examples::IpoptSetting s = examples::parse_ipopt_setting(t);
    // Accepted: a name before the first '=', and a value that is what its kind says.
    collo_fuzz::require(!s.name.empty() && t.compare(0, s.name.size() + 1, s.name + "=") == 0);
    if (s.kind == examples::IpoptSetting::Kind::number)
      collo_fuzz::require(std::isfinite(s.number));
    if (s.kind == examples::IpoptSetting::Kind::text)
      collo_fuzz::require(!s.text.empty() && s.text.find(' ') == std::string::npos);
    collo::IpoptOptions options;
    examples::apply_ipopt_settings(options, {t, t});
    collo_fuzz::require(options.integer_options.size() + options.numeric_options.size() +
                            options.string_options.size() ==
                        1);
  });
  return 0;
}
