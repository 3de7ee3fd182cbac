#include "systems/framework/cache_entry.h"

#include <gtest/gtest.h>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/constant_vector_source.h"
#include "tests/common/allocation_counter.h"

namespace slung {
namespace {

// Two outputs slicing one cache entry that counts its evaluations.
class SharedLaw final : public LeafSystem {
 public:
  SharedLaw() : LeafSystem("shared_law") {
    DeclareContinuousState(Eigen::Vector2d(1.0, 2.0));
    DeclareDiscreteState(Eigen::VectorXd::Constant(1, 5.0));
    DeclareNumericParameters(Eigen::VectorXd::Constant(1, 10.0));
    DeclareVectorInputPort("u", 1);
    law_ = &DeclareCacheEntry("law", 2, &SharedLaw::CalcLaw);
    DeclareVectorOutputPort("sum", 1, &SharedLaw::CalcSum, DirectFeedthrough::kYes);
    DeclareVectorOutputPort("twice", 1, &SharedLaw::CalcTwice, DirectFeedthrough::kYes);
  }
  const CacheEntry& law() const { return *law_; }
  mutable int calls = 0;

 private:
  void CalcLaw(const Context& c, Eigen::VectorXd* v) const {
    ++calls;
    (*v)[0] = c.get_continuous_state().sum() + c.get_discrete_state()[0] +
              c.get_numeric_parameters()[0] + get_input_port(0).Eval(c)[0] + c.get_time();
    (*v)[1] = 2.0 * (*v)[0];
  }
  void CalcSum(const Context& c, Eigen::VectorXd* y) const { (*y)[0] = law_->Eval(c)[0]; }
  void CalcTwice(const Context& c, Eigen::VectorXd* y) const { (*y)[0] = law_->Eval(c)[1]; }

  const CacheEntry* law_ = nullptr;
};

TEST(CacheEntryTest, DeclaredWithSizeAndIndex) {
  SharedLaw sys;
  EXPECT_EQ(sys.num_cache_entries(), 1);
  EXPECT_EQ(&sys.get_cache_entry(0), &sys.law());
  EXPECT_EQ(sys.law().cache_index(), 0);
  EXPECT_EQ(sys.law().size(), 2);
  EXPECT_EQ(sys.law().description(), "law");
  EXPECT_EQ(&sys.law().system(), &sys);
  auto c = sys.CreateDefaultContext();
  EXPECT_THROW(sys.EvalCacheEntry(*c, 1), std::out_of_range);
}

TEST(CacheEntryTest, ComputedOncePerEvaluationForSeveralOutputs) {
  SharedLaw sys;
  auto c = sys.CreateDefaultContext();
  sys.get_input_port(0).FixValue(c.get(), 1.0);
  EXPECT_EQ(sys.GetOutputPort("sum").Eval(*c)[0], 19.0);
  EXPECT_EQ(sys.GetOutputPort("twice").Eval(*c)[0], 38.0);
  EXPECT_EQ(sys.law().Eval(*c), Eigen::Vector2d(19.0, 38.0));
  EXPECT_EQ(&sys.EvalCacheEntry(*c, 0), &sys.law().Eval(*c));
  EXPECT_EQ(sys.calls, 1);
}

TEST(CacheEntryTest, RecomputedAfterEveryChangeOfTheContext) {
  SharedLaw sys;
  auto c = sys.CreateDefaultContext();
  sys.get_input_port(0).FixValue(c.get(), 1.0);
  EXPECT_EQ(sys.law().Eval(*c)[0], 19.0);
  c->SetTime(2.0);
  EXPECT_EQ(sys.GetOutputPort("twice").Eval(*c)[0], 42.0);
  EXPECT_EQ(sys.GetOutputPort("sum").Eval(*c)[0], 21.0);
  EXPECT_EQ(sys.calls, 2);
  c->get_mutable_continuous_state()[0] = 0.0;
  EXPECT_EQ(sys.law().Eval(*c)[0], 20.0);
  c->get_mutable_discrete_state()[0] = 0.0;
  EXPECT_EQ(sys.law().Eval(*c)[0], 15.0);
  c->get_mutable_numeric_parameters()[0] = 0.0;
  EXPECT_EQ(sys.law().Eval(*c)[0], 5.0);
  sys.get_input_port(0).FixValue(c.get(), 3.0);
  EXPECT_EQ(sys.GetOutputPort("sum").Eval(*c)[0], 7.0);
  EXPECT_EQ(sys.calls, 6);
}

TEST(CacheEntryTest, EachContextHasItsOwnValue) {
  SharedLaw sys;
  auto a = sys.CreateDefaultContext();
  auto b = sys.CreateDefaultContext();
  sys.get_input_port(0).FixValue(a.get(), 1.0);
  sys.get_input_port(0).FixValue(b.get(), 2.0);
  EXPECT_EQ(sys.law().Eval(*a)[0], 19.0);
  EXPECT_EQ(sys.law().Eval(*b)[0], 20.0);
  EXPECT_EQ(sys.law().Eval(*a)[0], 19.0);
  EXPECT_EQ(sys.calls, 2);
  SharedLaw other;
  EXPECT_THROW(other.law().Eval(*a), std::logic_error);
}

TEST(CacheEntryTest, InvalidatedWithTheDiagramInputAndDoesNotAllocate) {
  DiagramBuilder builder;
  auto* source = builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Constant(1, 1.0));
  auto* sys = builder.AddSystem<SharedLaw>();
  builder.Connect(source->get_output_port(), sys->get_input_port(0));
  builder.ExportOutput(sys->GetOutputPort("sum"));
  builder.ExportOutput(sys->GetOutputPort("twice"));
  auto diagram = builder.Build();
  auto context = diagram->CreateDefaultContext();
  const Context& leaf = diagram->GetSubsystemContext(*sys, *context);
  EXPECT_EQ(diagram->get_output_port(1).Eval(*context)[0], 38.0);
  // The source's value is a parameter of its own context: changing it reaches the cache.
  diagram->GetMutableSubsystemContext(*source, context.get()).get_mutable_numeric_parameters()[0] =
      4.0;
  EXPECT_EQ(sys->law().Eval(leaf)[0], 22.0);
  EXPECT_EQ(sys->calls, 2);
  if (!test::kAllocationCounting) GTEST_SKIP() << "allocation counting disabled";
  const long before = test::AllocationCount();
  double sink = 0.0;
  for (int i = 0; i < 20; ++i) {
    context->SetTime(0.1 * i);
    sink += diagram->get_output_port(0).Eval(*context)[0] +
            diagram->get_output_port(1).Eval(*context)[0];
  }
  EXPECT_EQ(test::AllocationCount(), before);
  EXPECT_EQ(sys->calls, 22);
  EXPECT_GT(sink, 0.0);
}

}  // namespace
}  // namespace slung
