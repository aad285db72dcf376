// Config fields declared once (core/fields.hpp): every checked field of every config struct
// is refused by its struct's validate() with a FieldError naming it, found by walking the
// struct's visit_fields() (so a field added later is covered without a new test).
#include "gammarl/core/fields.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <set>

#include "gammarl/algos/ppo/config.hpp"
#include "gammarl/algos/sac/config.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/discount/controller.hpp"
#include "gammarl/nn/network_config.hpp"

namespace gammarl {
namespace {

// Field number `target` (in visit order), if it is checked: set to a value its check refuses.
class BreakNth final : public FieldVisitor {
 public:
  explicit BreakNth(int target) : target_(target) {}
  void section(const std::string& name, const std::string&) override { section_ = name; }
  void field(const std::string& k, int64_t& v, const std::string&, const Allowed& a) override {
    if (mine(k, a.number != nullptr)) v = static_cast<int64_t>(bad(a));
  }
  void field(const std::string& k, uint64_t&, const std::string&, const Allowed&) override {
    mine(k, false);
  }
  void field(const std::string& k, double& v, const std::string&, const Allowed& a) override {
    if (mine(k, a.number != nullptr)) v = bad(a);
  }
  void field(const std::string& k, bool&, const std::string&, const Allowed&) override {
    mine(k, false);
  }
  void field(const std::string& k, std::string& v, const std::string&, const Allowed& a) override {
    if (mine(k, !a.choices.empty())) v = "no-such-choice";
  }
  void field(const std::string& k, std::vector<int64_t>& v, const std::string&,
             const Allowed& a) override {
    if (mine(k, a.number != nullptr)) v.push_back(static_cast<int64_t>(bad(a)));
  }
  bool reached() const { return index_ >= target_; }
  bool broke() const { return broke_; }
  std::string name() const { return name_; }

 private:
  bool mine(const std::string& key, bool checked) {
    if (++index_ != target_) return false;
    name_ = section_ + "." + key;
    broke_ = checked;
    return checked;
  }
  static double bad(const Allowed& a) {
    for (double x : {-1e9, -1.0, 0.0, 1.0, 5.0, 1e40})
      if (!a.number(x)) return x;
    ADD_FAILURE() << "no refused value for '" << a.text << "'";
    return 0;
  }
  int target_, index_ = -1;
  bool broke_ = false;
  std::string section_, name_;
};

template <typename Config>
int expect_every_checked_field_refused(
    const std::function<void(Config&, FieldVisitor&)>& visit,
    const std::function<void(const Config&)>& validate) {
  int checked = 0;
  for (int n = 0;; ++n) {
    Config c;
    BreakNth breaker(n);
    visit(c, breaker);
    if (!breaker.reached()) break;  // past the last field
    if (!breaker.broke()) continue;
    ++checked;
    try {
      validate(c);
      ADD_FAILURE() << breaker.name() << ": a refused value was accepted";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), breaker.name()) << e.what();
      EXPECT_NE(std::string(e.what()).find(breaker.name()), std::string::npos) << e.what();
    }
  }
  return checked;
}

TEST(Fields, EveryCheckedFieldIsRefusedByName) {
  EXPECT_GE(expect_every_checked_field_refused<ppo::PpoConfig>(ppo::visit_fields, ppo::validate), 10);
  EXPECT_GE(expect_every_checked_field_refused<sac::SacConfig>(sac::visit_fields, sac::validate), 10);
  EXPECT_GE(expect_every_checked_field_refused<nn::NetworkConfig>(nn::visit_fields, nn::validate), 4);
  EXPECT_GE(expect_every_checked_field_refused<discount::DiscountConfig>(discount::visit_fields,
                                                                        discount::validate),
            12);
}

TEST(Fields, DefaultsAreAllowedAndNamesAreUnique) {
  auto check = [](auto config, auto visit) {
    FieldNames names;
    visit(config, names);
    std::set<std::string> unique(names.names().begin(), names.names().end());
    EXPECT_EQ(unique.size(), names.names().size());
    FieldChecker checker;
    EXPECT_NO_THROW(visit(config, checker));
  };
  check(ppo::PpoConfig{}, ppo::visit_fields);
  check(sac::SacConfig{}, sac::visit_fields);
  check(nn::NetworkConfig{}, nn::visit_fields);
  check(discount::DiscountConfig{}, discount::visit_fields);
}

TEST(Fields, MessagesNameTheFieldTheValueAndWhatIsAllowed) {
  ppo::PpoConfig p;
  p.gae_lambda = 1.5;
  try {
    ppo::validate(p);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_STREQ(e.what(), "ppo.gae_lambda = 1.5 is invalid: expected a number in [0, 1]");
  }
  sac::SacConfig s;
  s.her_strategy = "later";
  try {
    sac::validate(s);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_STREQ(e.what(),
                 "sac.her_strategy = 'later' is invalid: expected one of future, final, episode");
  }
}

}  // namespace
}  // namespace gammarl
