#include "law/registry.hpp"

#include <stdexcept>

namespace dem {

namespace {

// ---------------------------------------------------------------- the registry: one line per law
// (The order is that of the names in error messages, not the defaults: the scene's defaults are
// ContactModelSettings' in law/contact_models.hpp, viscoelastic, mindlin_deresiewicz and own_omega, and
// the first rolling law, none, is not the default.)
std::vector<NormalLawEntry>& normal_registry() {
  static std::vector<NormalLawEntry> laws = {
      normal_law_entry<HertzViscoelastic>(),
      normal_law_entry<HertzRestitution>(),
  };
  return laws;
}
std::vector<TangentialLawEntry>& tangential_registry() {
  static std::vector<TangentialLawEntry> laws = {
      tangential_law_entry<MindlinDeresiewicz>(),
      tangential_law_entry<MindlinLinearSpring>(),
  };
  return laws;
}
std::vector<RollingLawEntry>& rolling_registry() {
  static std::vector<RollingLawEntry> laws = {
      rolling_law_entry<NoRolling>(),
      rolling_law_entry<RollingOwnOmega>(),
      rolling_law_entry<RollingRelativeOmega>(),
  };
  return laws;
}

template <class Entry>
std::vector<std::string> names_of(const std::vector<Entry>& laws) {
  std::vector<std::string> names;
  for (const Entry& e : laws) names.push_back(e.name);
  return names;
}

template <class Entry>
const Entry& find(const std::vector<Entry>& laws, const std::string& name, const char* key) {
  for (const Entry& e : laws)
    if (e.name == name) return e;
  std::string list;
  for (const Entry& e : laws) list += (list.empty() ? "" : ", ") + e.name;
  throw std::invalid_argument(std::string(key) + " = '" + name + "': not a registered law; expected one of: " + list);
}

template <class Entry>
void add(std::vector<Entry>& laws, Entry entry, const char* kind) {
  for (const Entry& e : laws)
    if (e.name == entry.name)
      throw std::logic_error(std::string("a ") + kind + " law named '" + entry.name + "' is registered already");
  laws.push_back(std::move(entry));
}

}  // namespace

const std::vector<NormalLawEntry>& normal_laws() { return normal_registry(); }
const std::vector<TangentialLawEntry>& tangential_laws() { return tangential_registry(); }
const std::vector<RollingLawEntry>& rolling_laws() { return rolling_registry(); }
std::vector<std::string> normal_law_names() { return names_of(normal_laws()); }
std::vector<std::string> tangential_law_names() { return names_of(tangential_laws()); }
std::vector<std::string> rolling_law_names() { return names_of(rolling_laws()); }

const NormalLawEntry& normal_law(const std::string& name) {
  return find(normal_laws(), name, "contact.normal.model");
}
const TangentialLawEntry& tangential_law(const std::string& name) {
  return find(tangential_laws(), name, "contact.tangential.model");
}
const RollingLawEntry& rolling_law(const std::string& name) {
  return find(rolling_laws(), name, "contact.rolling.model");
}

void add_normal_law(NormalLawEntry entry) { add(normal_registry(), std::move(entry), "normal"); }
void add_tangential_law(TangentialLawEntry entry) {
  if (entry.history.vectors() > kMaxHistoryVectors)
    throw std::logic_error("tangential law '" + entry.name + "': " + std::to_string(entry.history.vectors()) +
                           " history slots, at most kMaxHistoryVectors = " + std::to_string(kMaxHistoryVectors));
  add(tangential_registry(), std::move(entry), "tangential");
}
void add_rolling_law(RollingLawEntry entry) { add(rolling_registry(), std::move(entry), "rolling"); }

GenericLaw generic_law(const ContactModelSettings& s) {
  GenericLaw law;
  law.normal.law = normal_law(s.normal).make(s);
  law.tangential.law = tangential_law(s.tangential).make(s);
  law.rolling.law = rolling_law(s.rolling).make(s);
  return law;
}

std::string rolling_label(const std::string& rolling_name) {
  return rolling_name == NoRolling::kName ? "no_rolling" : "rolling_" + rolling_name;
}

bool half_overlap_lever_arm(const ContactModelSettings& s) {
  if (s.lever_arm == kLeverArmRadius) return false;
  if (s.lever_arm == kLeverArmHalfOverlap) return true;
  throw std::invalid_argument("contact.tangential.lever_arm = '" + s.lever_arm + "': expected one of: " +
                              kLeverArmRadius + ", " + kLeverArmHalfOverlap);
}

}  // namespace dem
