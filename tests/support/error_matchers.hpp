// SPDX-License-Identifier: MIT
#pragma once
// A Catch2 matcher on collo::Error for CHECK_THROWS_MATCHES: the exception is a collo::Error (a
// different type fails the check) and its message contains the given text.
//
//   CHECK_THROWS_MATCHES(f(), collo::Error, collo_test::MessageContains("--speed is 100"));

#include <catch2/catch.hpp>
#include <collo/error.hpp>
#include <string>

namespace collo_test {

class MessageContains : public Catch::MatcherBase<collo::Error> {
 public:
  explicit MessageContains(std::string part) : part_(std::move(part)) {}
  bool match(const collo::Error& e) const override {
    return std::string(e.what()).find(part_) != std::string::npos;
  }
  std::string describe() const override { return "has a message containing \"" + part_ + "\""; }

 private:
  std::string part_;
};

}  // namespace collo_test
