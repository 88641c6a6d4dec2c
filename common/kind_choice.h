// The kind chosen behind a seam (a task, a controller, a search algorithm,
// a representation) with its settings, as one value: which kind by its
// name, and that kind's own settings struct, whatever its type. A config
// holds one per seam, so a new kind brings its settings without a field in
// any shared struct. Copies are deep and compare by value, so configs stay
// plain values.
//
//   TaskChoice task = TaskChoice::Of(PushSpec{});   // PushSpec::kKind is "PUSH"
//   task.Get<PushSpec>().box_mass_kg                 // throws if it holds another
//   if (const PushSpec* push = task.Find<PushSpec>()) ...
#pragma once

#include <any>
#include <string>
#include <utility>

namespace molecube {

// Tag: which seam a choice is for, so that a task's choice is not a
// controller's.
template <class Seam>
class KindChoice {
 public:
  // A settings struct S names its kind in S::kKind and has operator==.
  template <class S>
  static KindChoice Of(S settings) {
    KindChoice choice;
    choice.kind_ = S::kKind;
    choice.settings_ = std::move(settings);
    choice.equal_ = [](const std::any& a, const std::any& b) {
      return std::any_cast<const S&>(a) == std::any_cast<const S&>(b);
    };
    return choice;
  }

  // A kind that is not registered, by the name a file gave it: it holds
  // no settings, and the seam's range check refuses it by that name.
  static KindChoice Unregistered(std::string kind) {
    KindChoice choice;
    choice.kind_ = std::move(kind);
    return choice;
  }

  // The kind's name, as files and messages spell it ("PUSH").
  const std::string& kind() const { return kind_; }
  // Whether the settings are an S.
  template <class S>
  bool Holds() const {
    return std::any_cast<S>(&settings_) != nullptr;
  }
  // The settings. Throws std::bad_any_cast when they are not an S.
  template <class S>
  const S& Get() const {
    return std::any_cast<const S&>(settings_);
  }
  template <class S>
  S& Get() {
    return std::any_cast<S&>(settings_);
  }
  // The settings, or nullptr when they are not an S.
  template <class S>
  const S* Find() const {
    return std::any_cast<S>(&settings_);
  }

  friend bool operator==(const KindChoice& a, const KindChoice& b) {
    if (a.kind_ != b.kind_ || a.settings_.type() != b.settings_.type())
      return false;
    return a.equal_ == nullptr || a.equal_(a.settings_, b.settings_);
  }

 private:
  std::string kind_;
  std::any settings_;
  bool (*equal_)(const std::any&, const std::any&) = nullptr;
};

}  // namespace molecube
