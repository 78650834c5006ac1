// Hostile specs over real HTTP (issue 13): a number beyond the double range was a 500; error
// messages echoed control characters and showed the server's absolute paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "server_test_support.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::InProcessServer;
using testing::PostJob;

json ErrorOf(const httplib::Result& res) {
  if (!res) return json();
  const json body = json::parse(res->body, nullptr, false);
  return body.is_object() && body.contains("error") ? body["error"] : json();
}

TEST(ServeApiInput, NumberBeyondTheDoubleRangeIs422AtItsField) {
  InProcessServer server;
  auto client = server.Client();
  auto res = PostJob(client, R"({"version":1,"scenario":"rail-sim","trials":1e309})");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 422) << res->body;
  EXPECT_EQ(ErrorOf(res)["field"], "/trials") << res->body;
  EXPECT_EQ(ErrorOf(res)["code"], "invalid_spec") << res->body;
}

TEST(ServeApiInput, ErrorMessagesCarryNoControlCharacters) {
  InProcessServer server;
  auto client = server.Client();
  auto res = PostJob(client, R"({"version":1,"scenario":"a\nb\u001b[2Jc"})");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 422) << res->body;
  const std::string message = ErrorOf(res)["message"].get<std::string>();
  EXPECT_TRUE(std::none_of(message.begin(), message.end(),
                           [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
      << message;
  EXPECT_NE(message.find("a\\nb\\x1b[2Jc"), std::string::npos) << message;
}

TEST(ServeApiInput, PathErrorsShowNoServerPathAndSayNothingAboutFilesOutside) {
  InProcessServer server;
  auto client = server.Client();
  auto post = [&](const std::string& run) {
    return PostJob(client, R"({"version":1,"filter":{"type":"ekf"},"scenario":{"robot":"rail",)"
                           R"("source":{"type":"recorded","run":")" + run + R"("}}})");
  };
  auto data = DataRoot::Find("");  // the root the in-process server reads
  ASSERT_TRUE(data.ok());
  const std::string root = data->dir().string();
  std::string first;
  for (const char* run : {"../../../../../../etc/passwd", "../../../../../../etc/no-such-file"}) {
    auto res = post(run);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 422) << res->body;
    EXPECT_EQ(ErrorOf(res)["field"], "/scenario/source/run");
    std::string message = ErrorOf(res)["message"].get<std::string>();
    EXPECT_EQ(message.find(root), std::string::npos) << message;
    message.erase(0, message.find("' "));
    if (first.empty()) first = message;
    EXPECT_EQ(message, first);
  }
  auto missing = post("enmt482/rail/no-such.csv");
  ASSERT_TRUE(missing);
  EXPECT_EQ(ErrorOf(missing)["message"].get<std::string>().find(root), std::string::npos) << missing->body;
}

}  // namespace
}  // namespace mcb::serve
