// The dashboard's admission rule, case by case (ws_server.hpp's "Access").
#include "clients/dashboard/admission.hpp"

#include <gtest/gtest.h>

namespace myofem::dashboard {
namespace {

TEST(Admission, WithoutATokenOnlyLoopbackHostsAndTheirOwnOriginsAreAdmitted) {
  EXPECT_EQ(admission_refusal({"", "127.0.0.1:8080", nullptr}, ""), "");
  EXPECT_EQ(admission_refusal({"http://127.0.0.1:8080", "127.0.0.1:8080", nullptr}, ""), "");
  EXPECT_EQ(admission_refusal({"HTTP://LOCALHOST:8080", "localhost:8080", nullptr}, ""), "");
  // A page of another site, and DNS rebinding (evil.example resolving to 127.0.0.1).
  EXPECT_EQ(admission_refusal({"http://evil.example", "127.0.0.1:8080", nullptr}, ""),
            "origin http://evil.example is not host 127.0.0.1:8080");
  EXPECT_EQ(admission_refusal({"http://evil.example:8080", "evil.example:8080", nullptr}, ""),
            "host evil.example:8080 is not this machine");
  EXPECT_EQ(admission_refusal({"http://x", "", nullptr}, ""), "origin http://x is not host ");
}

TEST(Admission, WithATokenTheTokenDecidesForAnyHost) {
  const std::string token = "0123456789abcdef";
  EXPECT_EQ(admission_refusal({"", "lab-pc:8080", token.c_str()}, token), "");
  EXPECT_EQ(admission_refusal({"http://lab-pc:8080", "lab-pc:8080", token.c_str()}, token), "");
  EXPECT_EQ(admission_refusal({"", "lab-pc:8080", nullptr}, token), "no or a wrong token");
  EXPECT_EQ(admission_refusal({"", "lab-pc:8080", "0123456789abcdeF"}, token),
            "no or a wrong token");
  EXPECT_EQ(admission_refusal({"", "lab-pc:8080", "0123456789abcde"}, token),
            "no or a wrong token");
  EXPECT_EQ(admission_refusal({"http://evil.example", "lab-pc:8080", token.c_str()}, token),
            "origin http://evil.example is not host lab-pc:8080");
}

}  // namespace
}  // namespace myofem::dashboard
