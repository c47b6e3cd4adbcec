#include "kinetri/campaign/report.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include "kinetri/campaign/journal.hpp"
#include "kinetri/io/atomic_file.hpp"

namespace kinetri::campaign {

namespace {

using nlohmann::json;

double finished_at(const json& r) {
  if (r.contains("exec") && r["exec"].is_object() && r["exec"].contains("finished_at") &&
      r["exec"]["finished_at"].is_number())
    return r["exec"]["finished_at"].get<double>();
  return 0;
}

std::optional<double> number_field(const json& r, const char* key) {
  if (r.contains(key) && r[key].is_number()) return r[key].get<double>();
  return std::nullopt;
}

json median(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

std::string fmt(const json& v) {
  if (!v.is_number()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v.get<double>());
  return buf;
}

struct Group {
  std::size_t scene;
  std::string number;
  Mode mode;
  std::map<std::string, std::size_t> count;  // by status, and "cases", "missing"
  std::vector<double> events_per_second, collisions_per_second;
  std::size_t repeat_sets = 0, repeat_sets_agreeing = 0;
};

}  // namespace

const json* pick_record(const std::vector<const json*>& records) {
  const json* best = nullptr;
  for (const json* r : records)
    if (is_complete((*r)["status"].get<std::string>())) return r;
  for (const json* r : records)
    if (!best || finished_at(*r) > finished_at(*best)) best = r;
  return best;
}

Merged merge(const Spec& spec, const std::vector<Case>& cases, const std::vector<json>& records) {
  Merged m;
  std::map<std::string, std::vector<const json*>> by_id;
  for (const json& r : records) by_id[r["id"].get<std::string>()].push_back(&r);
  std::set<std::string> ids;
  for (const Case& c : cases) ids.insert(c.id);
  for (const auto& [id, rs] : by_id)
    if (!ids.count(id)) ++m.foreign;

  // Groups in the order of their first case; repeat sets keyed by everything but repeat.
  std::vector<Group> groups;
  std::map<std::tuple<std::size_t, std::string, int>, std::size_t> group_of;
  using SetKey = std::tuple<std::size_t, std::optional<std::uint64_t>, std::string, int>;
  std::map<SetKey, std::vector<std::string>> hashes;   // event hashes of the ok repeats
  std::vector<SetKey> set_order;
  std::map<SetKey, std::size_t> set_group;
  std::map<std::string, std::size_t> totals;
  bool all_ok = true;
  for (const Case& c : cases) {
    const auto gk = std::make_tuple(c.scene, c.number, static_cast<int>(c.mode));
    auto [it, fresh] = group_of.try_emplace(gk, groups.size());
    if (fresh) groups.push_back(Group{c.scene, c.number, c.mode, {}, {}, {}, 0, 0});
    Group& g = groups[it->second];
    ++g.count["cases"];
    const SetKey sk{c.scene, c.seed, c.number, static_cast<int>(c.mode)};
    if (!set_group.count(sk)) set_order.push_back(sk), set_group[sk] = it->second;
    const auto found = by_id.find(c.id);
    const json* r = found == by_id.end() ? nullptr : pick_record(found->second);
    if (!r) {
      ++g.count["missing"];
      ++totals["missing"];
      all_ok = false;
      continue;
    }
    json line = *r;
    line["index"] = c.index;
    m.lines.push_back(std::move(line));
    const std::string st = (*r)["status"].get<std::string>();
    ++g.count[st];
    ++totals[st];
    if (st != "ok") {
      all_ok = false;
      continue;
    }
    if (auto v = number_field(*r, "events_per_second")) g.events_per_second.push_back(*v);
    if (auto v = number_field(*r, "collisions_per_second")) g.collisions_per_second.push_back(*v);
    if (r->contains("event_hash") && (*r)["event_hash"].is_string()) hashes[sk].push_back((*r)["event_hash"]);
  }

  json disagreements = json::array();
  for (const SetKey& sk : set_order) {
    const auto& h = hashes[sk];
    if (spec.repeat < 2 || h.size() < 2) continue;
    Group& g = groups[set_group[sk]];
    ++g.repeat_sets;
    if (std::all_of(h.begin(), h.end(), [&](const std::string& x) { return x == h.front(); })) {
      ++g.repeat_sets_agreeing;
      continue;
    }
    all_ok = false;
    const auto& [scene, seed, number, mode] = sk;
    disagreements.push_back({{"scene", spec.scenes[scene].path},
                             {"seed", seed ? json(*seed) : json(nullptr)},
                             {"number", number},
                             {"mode", mode_name(static_cast<Mode>(mode))},
                             {"event_hashes", h}});
  }

  static const char* const kStatuses[] = {"ok", "failed", "error", "timeout", "missing"};
  json jgroups = json::array();
  for (const Group& g : groups) {
    json j = {{"scene", spec.scenes[g.scene].path}, {"number", g.number}, {"mode", mode_name(g.mode)},
              {"cases", g.count.count("cases") ? g.count.at("cases") : 0}};
    for (const char* s : kStatuses) j[s] = g.count.count(s) ? g.count.at(s) : 0;
    j["median_events_per_second"] = median(g.events_per_second);
    j["median_collisions_per_second"] = median(g.collisions_per_second);
    j["repeat_sets"] = g.repeat_sets;
    j["repeat_sets_agreeing"] = g.repeat_sets_agreeing;
    jgroups.push_back(std::move(j));
  }
  json status = json::object();
  for (const char* s : kStatuses) status[s] = totals.count(s) ? totals.at(s) : 0;
  m.summary = {{"campaign", spec.name}, {"spec", spec.file},      {"cases", cases.size()},
               {"status", status},      {"groups", jgroups},      {"repeat_disagreements", disagreements},
               {"foreign_records", m.foreign}};
  m.all_ok = all_ok;

  // The table: one row per group.
  std::size_t w_scene = 5, w_number = 6;
  for (const Group& g : groups) {
    w_scene = std::max(w_scene, spec.scenes[g.scene].path.size());
    w_number = std::max(w_number, g.number.size());
  }
  auto row = [&](const std::string& scene, const std::string& number, const std::string& mode,
                 const std::vector<std::string>& cols) {
    char buf[64];
    std::string s = scene + std::string(w_scene - scene.size() + 2, ' ') + number +
                    std::string(w_number - number.size() + 2, ' ') + mode + std::string(mode.size() < 7 ? 7 - mode.size() : 1, ' ');
    const int widths[] = {6, 4, 7, 6, 8, 8, 12, 14, 8};
    for (std::size_t i = 0; i < cols.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%*s", widths[i], cols[i].c_str());
      s += buf;
    }
    return s + "\n";
  };
  m.table = "campaign " + spec.name + ": " + std::to_string(cases.size()) + " cases:";
  for (const char* s : kStatuses) {
    const std::size_t n = status[s].get<std::size_t>();
    if (n || std::string(s) != "missing") m.table += (std::string(s) == "ok" ? " " : ", ") + std::to_string(n) + " " + s;
  }
  m.table += "\n";
  m.table += row("scene", "number", "mode", {"cases", "ok", "failed", "error", "timeout", "missing", "median ev/s",
                                             "median coll/s", "repeats"});
  for (const json& j : jgroups) {
    const std::size_t sets = j["repeat_sets"], agree = j["repeat_sets_agreeing"];
    m.table += row(j["scene"], j["number"], j["mode"],
                   {std::to_string(j["cases"].get<std::size_t>()), std::to_string(j["ok"].get<std::size_t>()),
                    std::to_string(j["failed"].get<std::size_t>()), std::to_string(j["error"].get<std::size_t>()),
                    std::to_string(j["timeout"].get<std::size_t>()), std::to_string(j["missing"].get<std::size_t>()),
                    fmt(j["median_events_per_second"]), fmt(j["median_collisions_per_second"]),
                    sets ? std::to_string(agree) + "/" + std::to_string(sets) : std::string("-")});
  }
  for (const json& d : disagreements)
    m.table += "REPEATS DISAGREE: " + d["scene"].get<std::string>() + " " + d["number"].get<std::string>() + " " +
               d["mode"].get<std::string>() + " seed " + (d["seed"].is_null() ? "(scene's)" : d["seed"].dump()) +
               ": event hashes " + d["event_hashes"].dump() + "\n";
  if (m.foreign)
    m.table += "(" + std::to_string(m.foreign) + " cases in the journals are not in this spec; kept, not merged)\n";
  return m;
}

std::string write_merged(const std::filesystem::path& dir, const Merged& m) {
  std::string lines;
  for (const json& l : m.lines) lines += l.dump() + "\n";
  if (std::string e = io::atomic_write(dir / "results.jsonl", lines); !e.empty()) return e;
  return io::atomic_write(dir / "summary.json", m.summary.dump(2) + "\n");
}

}  // namespace kinetri::campaign
