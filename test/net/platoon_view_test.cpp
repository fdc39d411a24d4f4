// PlatoonView: a platoon's local node ids on a shared network, both ways. Its receivers live in
// the view (issue 12, scale: the shared network holds a small callback per train).
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "net/platoon_view.h"

namespace railcosim::net {
namespace {

// A shared network that keeps the callbacks and the broadcasts, for the test to drive.
class Recording final : public DeliveryModel {
 public:
  void attach(NodeId node, Receiver receiver) override { receivers[node] = std::move(receiver); }
  std::uint64_t broadcast(Message message) override {
    sent.push_back(message);
    return 99;
  }
  std::map<NodeId, Receiver> receivers;
  std::vector<Message> sent;
};

TEST(PlatoonView, TranslatesIdsBothWaysAndDeliversToTheReceiverOfEachLocalNode) {
  Recording shared;
  PlatoonView view(shared, 20);
  std::vector<std::pair<NodeId, Message>> got;
  for (NodeId local : {3u, 0u, 7u}) {  // out of order: the view's table grows as needed
    view.attach(local, [&got, local](const Message& m) { got.emplace_back(local, m); });
  }
  ASSERT_EQ(shared.receivers.size(), 3u);
  ASSERT_TRUE(shared.receivers.count(23) && shared.receivers.count(20) && shared.receivers.count(27));
  Message m;
  m.id = 5;
  m.source = 20;       // the platoon's leader
  m.destination = 27;  // its local train 7
  shared.receivers[27](m);
  m.source = 23;
  m.destination = 20;
  shared.receivers[20](m);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].first, 7u);
  EXPECT_EQ(got[0].second.source, 0u);
  EXPECT_EQ(got[0].second.destination, 7u);
  EXPECT_EQ(got[1].first, 0u);
  EXPECT_EQ(got[1].second.source, 3u);
  EXPECT_EQ(got[1].second.destination, 0u);
  Message out;
  out.source = 3;
  EXPECT_EQ(view.broadcast(out), 99u);
  ASSERT_EQ(shared.sent.size(), 1u);
  EXPECT_EQ(shared.sent[0].source, 23u);
}

}  // namespace
}  // namespace railcosim::net
