#include "campaigns/run_plan.h"

#include <charconv>
#include <optional>
#include <stdexcept>

#include "campaigns/campaign_results.h"
#include "core/random_stream.h"
#include "scenarios/overrides.h"
#include "scenarios/yaml_emitter.h"
#include "scenarios/yaml_reader.h"

namespace railcosim::campaigns {
namespace {

using scenarios::YamlNode;

// The shortest decimal that reads back to `v` (std::to_chars), so a database value and the
// scenario a run read are the same number.
YamlNode number_node(double v, const scenarios::SourceMark& mark) {
  YamlNode node;
  node.kind = YamlNode::Kind::scalar;
  node.mark = mark;
  node.scalar = shortest_decimal(v);
  return node;
}

Assignment assignment(const std::string& path, const scenarios::SourceMark& key_mark, YamlNode value) {
  Assignment a;
  a.path = path;
  a.key_mark = key_mark;
  a.stored = swept_value(value);
  a.value = std::move(value);
  return a;
}

std::uint64_t zip_length(const Campaign& c) { return c.zip.empty() ? 1 : c.zip.front().values.size(); }

}  // namespace

SweptValue swept_value(const YamlNode& value) {
  if (value.kind != YamlNode::Kind::scalar) return {SweptValue::Kind::text, scenarios::emit_flow(value)};
  const std::optional<double> number = scenarios::scalar_number(value);
  if (!number) return {SweptValue::Kind::text, value.scalar};
  const std::string& s = value.scalar;
  std::int64_t whole = 0;
  // A whole number in int64 is what read_integer reads too (a key such as a flood's seed).
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), whole);
  if (ec == std::errc() && end == s.data() + s.size()) return {SweptValue::Kind::integer, std::to_string(whole)};
  return {SweptValue::Kind::real, shortest_decimal(*number)};
}

std::string text_before_typed_values(const YamlNode& value) {
  return value.kind == YamlNode::Kind::scalar ? value.scalar : scenarios::emit_flow(value);
}

std::vector<std::string> columns_of(const Campaign& c) {
  std::vector<std::string> out;
  for (const SweptKey& k : c.grid) out.push_back(k.path);
  for (const SweptKey& k : c.zip) out.push_back(k.path);
  for (const SampledKey& k : c.monte_carlo.sample) out.push_back(k.path);
  return out;
}

std::uint64_t point_count(const Campaign& c) {
  std::uint64_t n = zip_length(c);
  for (const SweptKey& k : c.grid) n *= k.values.size();  // the loader bounds the product
  return n;
}

std::vector<Assignment> assignments_of(const Campaign& c, std::uint32_t point, std::uint32_t sample) {
  std::vector<Assignment> out;
  // Digits of the point number: the zip index fastest, then the grid keys from the last one.
  std::uint64_t rest = point;
  const std::uint64_t z = rest % zip_length(c);
  rest /= zip_length(c);
  std::vector<std::size_t> g(c.grid.size());
  for (std::size_t k = c.grid.size(); k-- > 0;) {
    g[k] = static_cast<std::size_t>(rest % c.grid[k].values.size());
    rest /= c.grid[k].values.size();
  }
  for (std::size_t k = 0; k < c.grid.size(); ++k) out.push_back(assignment(c.grid[k].path, c.grid[k].mark, c.grid[k].values[g[k]]));
  for (const SweptKey& k : c.zip) out.push_back(assignment(k.path, k.mark, k.values[z]));
  if (c.monte_carlo.sample.empty()) return out;
  core::RandomStream draws(c.seed, "campaign/point=" + std::to_string(point) + "/sample=" + std::to_string(sample));
  for (const SampledKey& k : c.monte_carlo.sample) {
    const Distribution& d = k.distribution;
    switch (d.kind) {
      case Distribution::Kind::uniform:
        out.push_back(assignment(k.path, k.mark, number_node(draws.uniform(d.a, d.b), k.mark)));
        break;
      case Distribution::Kind::normal:
        out.push_back(assignment(k.path, k.mark, number_node(draws.normal(d.a, d.b), k.mark)));
        break;
      case Distribution::Kind::choice:
        out.push_back(assignment(k.path, k.mark, d.choices[static_cast<std::size_t>(draws.uniform_index(d.choices.size()))]));
        break;
    }
  }
  return out;
}

RunPlan make_plan(const Campaign& c) {
  RunPlan plan;
  plan.columns = columns_of(c);
  plan.points = static_cast<std::uint32_t>(point_count(c));
  const std::uint32_t samples = c.monte_carlo.runs == 0 ? 1 : c.monte_carlo.runs;
  plan.runs.reserve(static_cast<std::size_t>(plan.points) * samples * c.seeds.size());
  for (std::uint32_t p = 0; p < plan.points; ++p) {
    for (std::uint32_t s = 0; s < samples; ++s) {
      const std::vector<Assignment> assignments = assignments_of(c, p, s);
      for (const std::uint64_t seed : c.seeds) {
        PlannedRun run;
        run.run_id = plan.runs.size() + 1;
        run.point = p;
        run.sample = s;
        run.seed = seed;
        run.assignments = assignments;
        plan.runs.push_back(std::move(run));
      }
    }
  }
  return plan;
}

void apply_assignments(YamlNode& tree, const std::vector<Assignment>& assignments) {
  for (const Assignment& a : assignments) scenarios::apply_override(tree, a.path, a.value, a.key_mark);
}

std::vector<PlannedRun> shard_of(const RunPlan& plan, std::uint32_t index, std::uint32_t count) {
  if (count == 0 || index == 0 || index > count) {
    throw std::invalid_argument("shard " + std::to_string(index) + " of " + std::to_string(count) +
                                ": expected 1 <= index <= count");
  }
  std::vector<PlannedRun> out;
  for (std::size_t i = index - 1; i < plan.runs.size(); i += count) out.push_back(plan.runs[i]);
  return out;
}

}  // namespace railcosim::campaigns
