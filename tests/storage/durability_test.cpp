// kill -9 at a random moment (seeded): every order whose orders().create() had returned, and
// every cycle a flush() had confirmed, is in the database afterwards, and the file is sound.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "inference/cycle.hpp"
#include "storage/sqlite.hpp"
#include "storage/store.hpp"
#include "tests/storage/temp_db.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

const CycleResult& paper_cycle() {
  static const CycleResult r = [] {
    const Domain d = testing::shipped_domain("supermarket");
    const WorldState s = testing::shipped_state("supermarket", "paper-state.json", d);
    return run_cycle(d, s);
  }();
  return r;
}

void say(int fd, const std::string& line) {
  const std::string text = line + "\n";
  // Short lines: a pipe write under PIPE_BUF bytes is atomic, so a kill never splits one.
  if (::write(fd, text.data(), text.size()) < 0) ::_exit(3);
}

// The child: a server taking orders and logging cycles as fast as it can, until killed.
[[noreturn]] void child(const std::string& path, int fd) {
  auto store = Store::open({.path = path});
  if (!store) ::_exit(2);
  if (!(*store)->runs().start("supermarket", "paper")) ::_exit(2);
  say(fd, "run");
  std::int64_t cycles = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  for (int i = 0; std::chrono::steady_clock::now() < give_up; ++i) {
    const auto order = (*store)->orders().create(i % 2 ? "soda" : "beer", "kiosk");
    if (!order) ::_exit(4);
    say(fd, "order " + std::to_string(order->id));  // the 202 goes out only now
    (*store)->on_cycle({1, "serve", "find_item", "not_seen(soda,shelf1)", paper_cycle()});
    (*store)->on_emotion({Emotion::kNeutral, Emotion::kSad, 0.5, "diagnosis", {0.2, 0.5}});
    ++cycles;
    if (i % 8 == 7 && (*store)->flush()) say(fd, "cycles " + std::to_string(cycles));
  }
  ::_exit(0);
}

TEST(Durability, AcknowledgedOrdersAndFlushedCyclesSurviveKill9) {
  paper_cycle();  // computed once, before forking
  std::mt19937 rng(20240605);
  std::uniform_int_distribution<int> delay_ms(0, 300);
  int rounds_with_orders = 0;
  for (int round = 0; round < 6; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    testing::TempDb tmp("kill9_" + std::to_string(round));
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      child(tmp.path(), fds[1]);
    }
    ::close(fds[1]);

    // Read the child's acknowledgements while it runs, so the pipe never fills. The seeded
    // delay counts from the first acknowledged order (so every round has something to lose,
    // however slow the machine); then kill, and read what is left.
    std::string received;
    char buf[4096];
    const auto read_some = [&](std::chrono::milliseconds wait) {
      pollfd p{fds[0], POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(wait.count())) <= 0) return false;
      const ssize_t n = ::read(fds[0], buf, sizeof buf);
      if (n <= 0) return false;
      received.append(buf, static_cast<std::size_t>(n));
      return true;
    };
    const auto now = [] { return std::chrono::steady_clock::now(); };
    const auto first_by = now() + std::chrono::seconds(20);
    while (received.find("order ") == std::string::npos && now() < first_by) {
      if (read_some(std::chrono::milliseconds(100))) continue;
      int early = 0;
      if (::waitpid(pid, &early, WNOHANG) == pid)
        FAIL() << "the child ended early, status " << early << ": " << received;
    }
    const auto kill_at = now() + std::chrono::milliseconds(delay_ms(rng));
    for (auto left = kill_at - now(); left.count() > 0; left = kill_at - now())
      read_some(std::chrono::duration_cast<std::chrono::milliseconds>(left) +
                std::chrono::milliseconds(1));
    ::kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the child ended on its own (status " << status << "): " << received;
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;)
      received.append(buf, static_cast<std::size_t>(n));
    ::close(fds[0]);

    std::set<std::int64_t> acked;
    std::int64_t flushed_cycles = 0;
    std::istringstream lines(received);
    for (std::string word; lines >> word;) {
      std::int64_t n = 0;
      if (word == "order" && lines >> n) acked.insert(n);
      if (word == "cycles" && lines >> n) flushed_cycles = n;
    }
    if (!acked.empty()) ++rounds_with_orders;

    auto store = Store::open({.path = tmp.path()});
    ASSERT_TRUE(store.ok()) << store.error().str();
    auto check = (*store)->integrity_check();
    ASSERT_TRUE(check.ok()) << check.error().str();
    EXPECT_EQ(*check, "ok");
    for (const std::int64_t id : acked) {
      const auto o = (*store)->orders().get(id);
      ASSERT_TRUE(o.ok()) << o.error().str();
      EXPECT_TRUE(o->has_value()) << "acknowledged order " << id << " is gone";
    }
    auto db = sqlite::Database::open(tmp.path(), 1000);
    EXPECT_GE(db.query_int("SELECT COUNT(*) FROM cycles"), flushed_cycles);
    // On restart the pending orders are there to resume or to fail with a reason.
    const auto pending = (*store)->orders().pending();
    ASSERT_TRUE(pending.ok());
    EXPECT_GE(pending->size(), acked.size());
    const auto failed = (*store)->orders().fail_pending("the server stopped before delivery");
    ASSERT_TRUE(failed.ok());
    EXPECT_EQ(failed->size(), pending->size());
    RecordProperty(
        "round_" + std::to_string(round),
        std::to_string(acked.size()) + " orders, " + std::to_string(flushed_cycles) + " cycles");
  }
  EXPECT_EQ(rounds_with_orders, 6) << "every round acknowledged an order before the kill";
}

}  // namespace
}  // namespace situate
