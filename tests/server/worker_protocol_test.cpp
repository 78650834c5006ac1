// The worker's report pipe: frames written by WorkerReporter are read back by
// WorkerReportParser whole, however the bytes are split on the way.
#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <string>

#include "serve/worker_protocol.h"

namespace mcb::serve {
namespace {

std::string WrittenThroughAPipe(void (*write_frames)(WorkerReporter&)) {
  int fds[2];
  EXPECT_EQ(pipe(fds), 0);
  {
    WorkerReporter reporter(fds[1]);
    write_frames(reporter);
  }
  close(fds[1]);
  std::string bytes;
  char buf[256];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;)
    bytes.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  return bytes;
}

TEST(WorkerProtocol, EveryFrameIsReadBackWhenTheBytesArriveOneAtATime) {
  const std::string bytes = WrittenThroughAPipe([](WorkerReporter& r) {
    r.Started(100, 7);
    r.Progress(12);
    r.Progress(40);
    r.Result("{\"a\":\n1}", "trial,x\n0,1\n");
  });
  WorkerReportParser parser;
  for (char c : bytes) ASSERT_TRUE(parser.Feed(std::string_view(&c, 1)));
  const WorkerReport& r = parser.report();
  EXPECT_TRUE(r.started);
  EXPECT_EQ(r.trials_total, 100u);
  EXPECT_EQ(r.trials_reused, 7u);
  EXPECT_EQ(r.trials_done, 40u);
  EXPECT_EQ(r.result_json, "{\"a\":\n1}");
  EXPECT_EQ(r.trials_csv, "trial,x\n0,1\n");
  EXPECT_FALSE(r.error);
}

TEST(WorkerProtocol, AnErrorIsOneLineAndProgressNeverGoesBack) {
  const std::string bytes = WrittenThroughAPipe([](WorkerReporter& r) {
    r.Progress(9);
    r.Progress(3);
    r.Error("the engine failed:\nout of range");
  });
  WorkerReportParser parser;
  ASSERT_TRUE(parser.Feed(bytes));
  EXPECT_EQ(parser.report().trials_done, 9u);
  EXPECT_EQ(parser.report().error, "the engine failed: out of range");
  EXPECT_FALSE(parser.report().result_json);
}

TEST(WorkerProtocol, AMalformedFrameStopsTheParser) {
  WorkerReportParser parser;
  EXPECT_FALSE(parser.Feed("P twelve\nP 3\n"));
  EXPECT_EQ(parser.report().trials_done, 0u);
}

}  // namespace
}  // namespace mcb::serve
