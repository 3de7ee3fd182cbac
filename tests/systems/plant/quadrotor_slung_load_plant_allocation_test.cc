// Checks that the plant's right-hand side and its output callbacks do not allocate.
//
// Every allocation is counted twice over: the global operator new/delete are replaced, and
// malloc/calloc/realloc are interposed (Eigen allocates with malloc, not operator new), both
// forwarding to glibc. Sanitizer builds intercept these functions themselves, so the test is
// skipped there.

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

#include "systems/framework/context.h"
#include "systems/framework/diagram.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "tests/common/allocation_counter.h"

namespace slung {
namespace {

using test::CountAllocations;

using Eigen::Vector3d;
using Eigen::VectorXd;

// Sanity check of the counter itself: it must see an Eigen heap vector and a `new`.
TEST(QuadrotorSlungLoadPlantAllocationTest, CounterSeesAllocations) {
  if (!SLUNG_COUNT_ALLOCATIONS) GTEST_SKIP() << "sanitizer build";
  volatile int size = 50;
  const long eigen = CountAllocations([&] {
    VectorXd v(size);
    v.setZero();
    EXPECT_EQ(v.sum(), 0.0);
  });
  EXPECT_GE(eigen, 1);
  // The pointer escapes, so the compiler may not elide the new/delete pair.
  const long plain = CountAllocations([] {
    auto p = std::make_unique<double>(1.0);
    asm volatile("" : : "g"(p.get()) : "memory");
  });
  EXPECT_GE(plain, 1);
}

class TimeVaryingInputs final : public LeafSystem {
 public:
  TimeVaryingInputs() : LeafSystem("inputs") {
    DeclareVectorOutputPort("thrust", 1, &TimeVaryingInputs::CalcThrust, DirectFeedthrough::kNo);
    DeclareVectorOutputPort("vector", 3, &TimeVaryingInputs::CalcVector, DirectFeedthrough::kNo);
  }

 private:
  void CalcThrust(const Context& c, VectorXd* v) const { (*v)[0] = 15.0 + c.get_time(); }
  void CalcVector(const Context& c, VectorXd* v) const { *v << 0.01 * c.get_time(), -0.02, 0.03; }
};

TEST(QuadrotorSlungLoadPlantAllocationTest, DerivativesAndOutputsDoNotAllocate) {
  if (!SLUNG_COUNT_ALLOCATIONS) GTEST_SKIP() << "sanitizer build";
  DiagramBuilder builder;
  auto* plant = builder.AddSystem<QuadrotorSlungLoadPlant>(
      SlungLoadParameters{},
      QuadrotorSlungLoadPlant::MakeState(Vector3d(1, 2, 3), 0.3, -0.4, 0.5, 0.6));
  auto* inputs = builder.AddSystem<TimeVaryingInputs>();
  builder.Connect(inputs->GetOutputPort("thrust"), plant->thrust_input());
  builder.Connect(inputs->GetOutputPort("vector"), plant->torque_input());
  builder.Connect(inputs->GetOutputPort("vector"), plant->force_quadrotor_input());
  builder.Connect(inputs->GetOutputPort("vector"), plant->force_payload_input());
  auto diagram = builder.Build();
  auto context = diagram->CreateDefaultContext();
  const Context& plant_context = diagram->GetSubsystemContext(*plant, *context);
  VectorXd xdot(diagram->num_continuous_states());

  const auto evaluate_all = [&] {
    plant->CalcTimeDerivatives(plant_context, xdot.head(19));
    diagram->CalcTimeDerivatives(*context, xdot);
    for (int i = 0; i < plant->num_output_ports(); ++i) {
      plant->get_output_port(i).Eval(plant_context);
    }
    EXPECT_TRUE(plant->CheckInvariants(plant_context).empty());
  };
  evaluate_all();  // warm-up: caches are sized on first use
  double t = 0.0;
  const long count = CountAllocations([&] {
    for (int k = 0; k < 10; ++k) {
      t += 0.01;
      context->SetTime(t);  // invalidates the output caches
      plant->CalcTimeDerivatives(plant_context, xdot.head(19));
      diagram->CalcTimeDerivatives(*context, xdot);
      for (int i = 0; i < plant->num_output_ports(); ++i) {
        plant->get_output_port(i).Eval(plant_context);
      }
    }
  });
  EXPECT_EQ(count, 0);
  EXPECT_TRUE(xdot.allFinite());
  // The same through fixed inputs on a standalone plant.
  const QuadrotorSlungLoadPlant alone;
  auto alone_context = alone.CreateDefaultContext();
  alone.thrust_input().FixValue(alone_context.get(), 14.0);
  alone.torque_input().FixValue(alone_context.get(), Vector3d(0.01, 0, 0));
  alone.force_quadrotor_input().FixValue(alone_context.get(), Vector3d::Zero());
  alone.force_payload_input().FixValue(alone_context.get(), Vector3d::Zero());
  VectorXd alone_xdot(19);
  alone.CalcTimeDerivatives(*alone_context, alone_xdot);
  EXPECT_EQ(CountAllocations([&] { alone.CalcTimeDerivatives(*alone_context, alone_xdot); }), 0);
}

}  // namespace
}  // namespace slung
