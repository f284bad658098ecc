#include "stats_output.hpp"

#include <fmt/core.h>

#include <cmath>
#include <functional>

#include "mightysim/stats/error.hpp"

namespace mightysim::cli::stats_output {

namespace {

using stats::TTestKind;

Json num(const std::optional<double>& v) {
  return v ? Json(*v) : Json(nullptr);
}

Json notes_json(const std::vector<std::string>& notes) {
  Json a = Json::array();
  for (const auto& n : notes) a.push_back(n);
  return a;
}

// Markdown numbers: 10 significant digits (JSON and CSV carry full precision).
std::string md(double v) {
  return fmt::format("{:.10g}", v);
}
std::string md(const std::optional<double>& v) {
  return v ? md(*v) : std::string("undefined");
}
// fmt, not "[" + s + ...: g++ 12 warns falsely (-Wrestrict) on literal + std::string.
std::string interval(double lo, double hi) {
  return fmt::format("[{}, {}]", md(lo), md(hi));
}
std::string md_bool(const std::optional<bool>& v) {
  return v ? (*v ? "yes" : "no") : std::string("undefined");
}

// Escapes what would break a Markdown table cell.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

std::string row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const auto& c : cells) out += fmt::format(" {} |", cell(c));
  return out + "\n";
}

std::string header(const std::vector<std::string>& cells) {
  std::string out = row(cells) + "|";
  for (std::size_t i = 0; i < cells.size(); ++i) out += i == 0 ? ":---|" : "---:|";
  return out + "\n";
}

std::string notes_markdown(const std::vector<std::string>& notes) {
  if (notes.empty()) return "";
  std::string out = "\n### Notes\n\n";
  for (const auto& n : notes) out += "- " + n + "\n";
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_value(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csv_field(v.get<std::string>());
  return csv_field(v.dump());
}

Json descriptive_json(const stats::Descriptive& d) {
  Json j;
  j["n"] = d.n;
  j["mean"] = d.mean;
  j["variance"] = d.variance;
  j["sd"] = d.sd;
  j["se"] = d.se;
  j["min"] = d.min;
  j["q1"] = d.q1;
  j["median"] = d.median;
  j["q3"] = d.q3;
  j["max"] = d.max;
  j["ci95_low"] = d.ci_low;
  j["ci95_high"] = d.ci_high;
  return j;
}

Json sample_json(const std::string& label, const stats::SampleSummary& s,
                 const std::optional<stats::Descriptive>& d) {
  Json j;
  j["n"] = s.n;
  j["mean"] = s.mean;
  j["variance"] = s.variance;
  j["sd"] = std::sqrt(s.variance);
  j["source"] = label;
  if (d) {
    const Json extra = descriptive_json(*d);  // named: items() does not extend its lifetime
    for (const auto& [key, value] : extra.items()) {
      if (!j.contains(key)) j[key] = value;
    }
  }
  return j;
}

void flatten(const Json& j, const std::string& prefix, std::string& out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      flatten(value, prefix.empty() ? key : prefix + "." + key, out);
    }
  } else if (j.is_array()) {
    if (j.empty()) return;
    for (std::size_t i = 0; i < j.size(); ++i) flatten(j[i], prefix + "." + std::to_string(i), out);
  } else {
    out += csv_field(prefix) + "," + csv_value(j) + "\n";
  }
}

const char* tail_name(const std::optional<stats::Tail>& t) {
  if (!t) return "undefined";
  return *t == stats::Tail::Lower ? "lower" : "upper";
}

}  // namespace

Format parse_format(const std::string& name) {
  if (name == "md" || name == "markdown") return Format::Markdown;
  if (name == "csv") return Format::Csv;
  if (name == "json") return Format::Json;
  throw stats::InputError("--format: expected md, csv or json, got '" + name + "'");
}

std::string flatten_csv(const Json& j) {
  std::string out = "key,value\n";
  flatten(j, "", out);
  return out;
}

// ------------------------------------------------------------------------ describe

Json describe_json(const std::vector<std::string>& labels,
                   const std::vector<stats::Descriptive>& results) {
  Json j;
  j["samples"] = Json::array();
  std::vector<std::string> notes;
  for (std::size_t i = 0; i < results.size(); ++i) {
    Json s;
    s["source"] = labels[i];
    const Json d = descriptive_json(results[i]);
    for (const auto& [key, value] : d.items()) s[key] = value;
    j["samples"].push_back(s);
    for (const auto& n : results[i].notes) notes.push_back(labels[i] + ": " + n);
  }
  j["quantile_definition"] = "type 7 (R default, numpy linear)";
  j["notes"] = notes_json(notes);
  return j;
}

std::string describe_markdown(const std::vector<std::string>& labels,
                              const std::vector<stats::Descriptive>& results) {
  std::vector<std::string> head = {""};
  for (const auto& l : labels) head.push_back(l);
  std::string out = "## Descriptive statistics\n\n" + header(head);
  const auto line = [&](const std::string& name,
                        const std::function<std::string(const stats::Descriptive&)>& f) {
    std::vector<std::string> cells = {name};
    for (const auto& d : results) cells.push_back(f(d));
    out += row(cells);
  };
  line("n", [](const auto& d) { return std::to_string(d.n); });
  line("mean", [](const auto& d) { return md(d.mean); });
  line("variance (n - 1)", [](const auto& d) { return md(d.variance); });
  line("sd", [](const auto& d) { return md(d.sd); });
  line("standard error", [](const auto& d) { return md(d.se); });
  line("min", [](const auto& d) { return md(d.min); });
  line("Q1 (type 7)", [](const auto& d) { return md(d.q1); });
  line("median", [](const auto& d) { return md(d.median); });
  line("Q3 (type 7)", [](const auto& d) { return md(d.q3); });
  line("max", [](const auto& d) { return md(d.max); });
  line("95% CI of the mean (t)", [](const auto& d) { return interval(d.ci_low, d.ci_high); });
  std::vector<std::string> notes;
  for (std::size_t i = 0; i < results.size(); ++i) {
    for (const auto& n : results[i].notes) notes.push_back(labels[i] + ": " + n);
  }
  return out + notes_markdown(notes);
}

std::string describe_csv(const std::vector<std::string>& labels,
                         const std::vector<stats::Descriptive>& results) {
  std::string out = "source,n,mean,variance,sd,se,min,q1,median,q3,max,ci95_low,ci95_high\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    out += csv_field(labels[i]);
    const Json d = descriptive_json(results[i]);
    for (const auto& [key, value] : d.items()) {
      out += ',';
      out += csv_value(value);
    }
    out += "\n";
  }
  return out;
}

// ------------------------------------------------------------------------ compare

Json compare_json(const std::string& label_a, const std::string& label_b,
                  const stats::CompareResult& r,
                  const std::optional<stats::BootstrapResult>& bootstrap) {
  Json j;
  j["a"] = sample_json(label_a, r.a, r.describe_a);
  j["b"] = sample_json(label_b, r.b, r.describe_b);
  j["alpha"] = r.options.alpha;
  j["hypothesized_difference"] = r.options.hypothesized_difference;
  j["variance_test"] = stats::to_string(r.options.variance_test);

  const auto& f = r.f_test;
  Json jf;
  jf["f"] = num(f.f);
  jf["df_a"] = f.df_a;
  jf["df_b"] = f.df_b;
  jf["p_one_tail"] = num(f.p_one_tail);
  jf["f_critical_one_tail"] = num(f.f_critical_one_tail);
  jf["p_two_sided"] = num(f.p_two_sided);
  jf["tail"] = f.tail ? Json(tail_name(f.tail)) : Json(nullptr);
  jf["p_lower"] = num(f.p_lower);
  jf["p_upper"] = num(f.p_upper);
  jf["f_critical_lower"] = f.f_critical_lower;
  jf["f_critical_upper"] = f.f_critical_upper;
  j["f_test"] = jf;

  const auto& p = r.pooled;
  Json jp;
  jp["t"] = num(p.t);
  jp["df"] = p.df;
  jp["pooled_variance"] = p.pooled_variance;
  jp["p_one_tail"] = num(p.p_one_tail);
  jp["p_two_tail"] = num(p.p_two_tail);
  jp["t_critical_one_tail"] = p.t_critical_one_tail;
  jp["t_critical_two_tail"] = p.t_critical_two_tail;
  jp["mean_difference"] = p.mean_difference;
  j["t_pooled"] = jp;

  const auto& w = r.welch;
  Json jw;
  jw["t"] = num(w.t);
  jw["df"] = num(w.df);
  jw["df_rounded"] = num(w.df_rounded);
  jw["p_one_tail"] = num(w.p_one_tail);
  jw["p_two_tail"] = num(w.p_two_tail);
  jw["t_critical_one_tail"] = num(w.t_critical_one_tail);
  jw["t_critical_two_tail"] = num(w.t_critical_two_tail);
  jw["p_two_tail_unrounded"] = num(w.p_two_tail_unrounded);
  jw["p_one_tail_unrounded"] = num(w.p_one_tail_unrounded);
  jw["t_critical_two_tail_unrounded"] = num(w.t_critical_two_tail_unrounded);
  jw["mean_difference"] = w.mean_difference;
  j["t_welch"] = jw;

  j["chosen_t_test"] = stats::to_string(r.choice.chosen);
  Json jc;
  jc["variance_test"] = stats::to_string(r.choice.variance_test);
  jc["variances_unequal"] = r.choice.variances_unequal;
  jc["reason"] = r.choice.reason;
  jc["paper_rule"] =
      r.choice.paper_rule ? Json(stats::to_string(*r.choice.paper_rule)) : Json(nullptr);
  jc["choice_differs"] = r.choice.choice_differs ? Json(*r.choice.choice_differs) : Json(nullptr);
  jc["conclusion_differs"] =
      r.choice.conclusion_differs ? Json(*r.choice.conclusion_differs) : Json(nullptr);
  jc["means_differ"] = r.choice.means_differ ? Json(*r.choice.means_differ) : Json(nullptr);
  j["test_choice"] = jc;

  if (r.mann_whitney) {
    const auto& m = *r.mann_whitney;
    Json jm;
    jm["u"] = m.u;
    jm["p_two_sided"] = num(m.p_two_sided);
    jm["method"] = stats::to_string(m.method);
    jm["u_b"] = m.u_b;
    jm["z"] = num(m.z);
    jm["ties"] = m.ties;
    j["mann_whitney"] = jm;
  } else {
    j["mann_whitney"] = nullptr;
  }

  Json je;
  je["cohen_d"] = num(r.effect.cohen_d);
  je["hedges_g"] = num(r.effect.hedges_g);
  je["a12"] = num(r.effect.a12);
  je["a12_magnitude"] =
      r.effect.a12_magnitude ? Json(stats::to_string(*r.effect.a12_magnitude)) : Json(nullptr);
  j["effect"] = je;

  std::vector<std::string> notes = r.notes;
  if (bootstrap) {
    Json jb;
    jb["resamples"] = bootstrap->resamples;
    jb["seed"] = bootstrap->seed;
    jb["level"] = bootstrap->level;
    jb["observed_difference"] = bootstrap->observed_difference;
    jb["standard_error"] = bootstrap->standard_error;
    jb["ci_low"] = bootstrap->ci_low;
    jb["ci_high"] = bootstrap->ci_high;
    j["bootstrap"] = jb;
    notes.insert(notes.end(), bootstrap->notes.begin(), bootstrap->notes.end());
  }
  j["notes"] = notes_json(notes);
  return j;
}

std::string compare_markdown(const std::string& label_a, const std::string& label_b,
                             const stats::CompareResult& r,
                             const std::optional<stats::BootstrapResult>& bootstrap) {
  const auto& f = r.f_test;
  const auto& p = r.pooled;
  const auto& w = r.welch;
  const bool pooled_chosen = r.choice.chosen == TTestKind::Pooled;
  const std::string a = "A: " + label_a;
  const std::string b = "B: " + label_b;
  std::string out;

  if (r.describe_a || r.describe_b) {
    out += "## Samples\n\n" + header({"", a, b});
    const auto d = [&](const std::optional<stats::Descriptive>& x,
                       const std::function<std::string(const stats::Descriptive&)>& g) {
      return x ? g(*x) : std::string("(summary given)");
    };
    const auto line = [&](const std::string& name,
                          const std::function<std::string(const stats::Descriptive&)>& g) {
      out += row({name, d(r.describe_a, g), d(r.describe_b, g)});
    };
    line("n", [](const auto& x) { return std::to_string(x.n); });
    line("mean", [](const auto& x) { return md(x.mean); });
    line("variance (n - 1)", [](const auto& x) { return md(x.variance); });
    line("sd", [](const auto& x) { return md(x.sd); });
    line("standard error", [](const auto& x) { return md(x.se); });
    line("min", [](const auto& x) { return md(x.min); });
    line("Q1 (type 7)", [](const auto& x) { return md(x.q1); });
    line("median", [](const auto& x) { return md(x.median); });
    line("Q3 (type 7)", [](const auto& x) { return md(x.q3); });
    line("max", [](const auto& x) { return md(x.max); });
    line("95% CI of the mean (t)", [](const auto& x) { return interval(x.ci_low, x.ci_high); });
    out += "\n";
  }

  out += "## F-Test Two-Sample for Variances\n\n" + header({"", a, b});
  out += row({"Mean", md(r.a.mean), md(r.b.mean)});
  out += row({"Variance", md(r.a.variance), md(r.b.variance)});
  out += row({"Observations", std::to_string(r.a.n), std::to_string(r.b.n)});
  out += row({"df", md(f.df_a), md(f.df_b)});
  out += row({"F", md(f.f), ""});
  out += row({"P(F<=f) one-tail", md(f.p_one_tail), ""});
  out += row({"F Critical one-tail", md(f.f_critical_one_tail), ""});
  out += row({"P two-sided (2 min(lower, upper))", md(f.p_two_sided), ""});
  out += "\nToolPak convention: the one-tail rows are on F's side (" +
         std::string(tail_name(f.tail)) +
         " tail here): for F < 1, P(F <= f) and the alpha quantile; for F >= 1, P(F >= f) and "
         "the 1 - alpha quantile.\n\n";

  const std::string pooled_title = std::string("## t-Test: Two-Sample Assuming Equal Variances") +
                                   (pooled_chosen ? " (chosen)" : "");
  out += pooled_title + "\n\n" + header({"", a, b});
  out += row({"Mean", md(r.a.mean), md(r.b.mean)});
  out += row({"Variance", md(r.a.variance), md(r.b.variance)});
  out += row({"Observations", std::to_string(r.a.n), std::to_string(r.b.n)});
  out += row({"Pooled Variance", md(p.pooled_variance), ""});
  out += row({"Hypothesized Mean Difference", md(p.hypothesized_difference), ""});
  out += row({"df", md(p.df), ""});
  out += row({"t Stat", md(p.t), ""});
  out += row({"P(T<=t) one-tail", md(p.p_one_tail), ""});
  out += row({"t Critical one-tail", md(p.t_critical_one_tail), ""});
  out += row({"P(T<=t) two-tail", md(p.p_two_tail), ""});
  out += row({"t Critical two-tail", md(p.t_critical_two_tail), ""});
  out += "\n";

  out += std::string("## t-Test: Two-Sample Assuming Unequal Variances") +
         (pooled_chosen ? "" : " (chosen)") + "\n\n" + header({"", a, b});
  out += row({"Mean", md(r.a.mean), md(r.b.mean)});
  out += row({"Variance", md(r.a.variance), md(r.b.variance)});
  out += row({"Observations", std::to_string(r.a.n), std::to_string(r.b.n)});
  out += row({"Hypothesized Mean Difference", md(w.hypothesized_difference), ""});
  out += row({"df", md(w.df_rounded), ""});
  out += row({"t Stat", md(w.t), ""});
  out += row({"P(T<=t) one-tail", md(w.p_one_tail), ""});
  out += row({"t Critical one-tail", md(w.t_critical_one_tail), ""});
  out += row({"P(T<=t) two-tail", md(w.p_two_tail), ""});
  out += row({"t Critical two-tail", md(w.t_critical_two_tail), ""});
  out += row({"df (Welch-Satterthwaite, unrounded)", md(w.df), ""});
  out += row({"P two-tail (unrounded df, as R's t.test)", md(w.p_two_tail_unrounded), ""});
  out +=
      "\nToolPak labels: \"P(T<=t) one-tail\" is P(T >= |t|), the tail beyond the observed "
      "statistic, and \"two-tail\" is twice that. As ToolPak does, the Welch df is rounded to "
      "the nearest integer for its p-values and critical values.\n\n";

  out += "## Test choice\n\n";
  out += "- chosen: **" + std::string(stats::to_string(r.choice.chosen)) +
         "** t-test: " + r.choice.reason + "\n";
  out += "- the paper's rule (\"F > F Critical - Unequal Variances\", inverted when F < 1): " +
         (r.choice.paper_rule ? std::string(stats::to_string(*r.choice.paper_rule)) : "undefined") +
         "; choice differs: " + md_bool(r.choice.choice_differs) +
         "; conclusion differs: " + md_bool(r.choice.conclusion_differs) + "\n";
  out += "- means differ at alpha " + md(r.options.alpha) +
         " (chosen test, two-tail): " + md_bool(r.choice.means_differ) + "\n\n";

  if (r.mann_whitney) {
    const auto& m = *r.mann_whitney;
    out +=
        "## Mann-Whitney U (two-sided)\n\n" + header({"U of A", "U of B", "p two-sided", "method"});
    out += row({md(m.u), md(m.u_b), md(m.p_two_sided),
                std::string(stats::to_string(m.method)) +
                    (m.method == stats::MannWhitneyMethod::Exact
                         ? " (no ties, both n < 50)"
                         : " (normal, tie and continuity corrected)")});
    out += "\n";
  }
  out += "## Effect sizes (A minus B)\n\n" +
         header({"Cohen's d (pooled sd)", "Hedges' g (exact J)", "A12", "A12 magnitude"});
  out += row({md(r.effect.cohen_d), md(r.effect.hedges_g), md(r.effect.a12),
              r.effect.a12_magnitude ? stats::to_string(*r.effect.a12_magnitude) : "undefined"});
  out += "\n";
  std::vector<std::string> notes = r.notes;
  if (bootstrap) {
    out += "## Bootstrap of mean(A) - mean(B)\n\n" +
           header({"resamples", "seed", "observed", "bootstrap se",
                   md(bootstrap->level * 100) + "% percentile interval"});
    out += row({std::to_string(bootstrap->resamples), std::to_string(bootstrap->seed),
                md(bootstrap->observed_difference), md(bootstrap->standard_error),
                interval(bootstrap->ci_low, bootstrap->ci_high)});
    notes.insert(notes.end(), bootstrap->notes.begin(), bootstrap->notes.end());
  }
  return out + notes_markdown(notes);
}

// ------------------------------------------------------------------------ groups

Json groups_json(const std::vector<std::string>& labels, const stats::GroupsResult& r) {
  Json j;
  j["groups"] = Json::array();
  for (std::size_t i = 0; i < r.groups.size(); ++i) {
    Json g;
    g["source"] = labels[i];
    const Json d = descriptive_json(r.groups[i]);
    for (const auto& [key, value] : d.items()) g[key] = value;
    j["groups"].push_back(g);
  }
  Json kw;
  kw["h"] = num(r.kruskal_wallis.h);
  kw["df"] = r.kruskal_wallis.df;
  kw["p"] = num(r.kruskal_wallis.p);
  j["kruskal_wallis"] = kw;
  Json wa;
  wa["f"] = num(r.welch_anova.f);
  wa["df1"] = r.welch_anova.df1;
  wa["df2"] = num(r.welch_anova.df2);
  wa["p"] = num(r.welch_anova.p);
  j["welch_anova"] = wa;
  j["pairs"] = Json::array();
  for (const auto& p : r.pairs) {
    Json jp;
    jp["a"] = labels[p.first];
    jp["b"] = labels[p.second];
    jp["mean_difference"] = p.welch.mean_difference;
    jp["welch_t"] = num(p.welch.t);
    jp["welch_df"] = num(p.welch.df);
    jp["welch_p_two_tail"] = num(p.welch.p_two_tail_unrounded);
    jp["welch_p_holm"] = num(p.p_welch_holm);
    jp["mann_whitney_u"] = p.mann_whitney.u;
    jp["mann_whitney_p_two_sided"] = num(p.mann_whitney.p_two_sided);
    jp["mann_whitney_method"] = stats::to_string(p.mann_whitney.method);
    jp["mann_whitney_p_holm"] = num(p.p_mann_whitney_holm);
    jp["cohen_d"] = num(p.cohen_d);
    jp["hedges_g"] = num(p.hedges_g);
    jp["a12"] = p.a12;
    jp["a12_magnitude"] = stats::to_string(p.a12_magnitude);
    j["pairs"].push_back(jp);
  }
  j["notes"] = notes_json(r.notes);
  return j;
}

std::string groups_markdown(const std::vector<std::string>& labels, const stats::GroupsResult& r) {
  std::string out = describe_markdown(labels, r.groups);
  // describe_markdown appended the groups' own notes; the full list follows at the end.
  if (const auto pos = out.find("\n### Notes"); pos != std::string::npos) out.erase(pos);
  out += "\n## Across all groups\n\n" + header({"test", "statistic", "df", "p"});
  out += row({"Kruskal-Wallis H (tie-corrected)", md(r.kruskal_wallis.h), md(r.kruskal_wallis.df),
              md(r.kruskal_wallis.p)});
  out += row({"Welch's one-way ANOVA F", md(r.welch_anova.f),
              md(r.welch_anova.df1) + ", " + md(r.welch_anova.df2), md(r.welch_anova.p)});
  out += "\n## Pairs (first minus second; Holm over the " + std::to_string(r.pairs.size()) +
         " pairs, per test)\n\n";
  out += header({"pair", "mean diff", "Welch t", "df", "p", "p Holm", "U", "MW p", "MW p Holm",
                 "MW method", "A12", "magnitude", "Hedges' g"});
  for (const auto& p : r.pairs) {
    out += row({labels[p.first] + " vs " + labels[p.second], md(p.welch.mean_difference),
                md(p.welch.t), md(p.welch.df), md(p.welch.p_two_tail_unrounded), md(p.p_welch_holm),
                md(p.mann_whitney.u), md(p.mann_whitney.p_two_sided), md(p.p_mann_whitney_holm),
                stats::to_string(p.mann_whitney.method), md(p.a12),
                stats::to_string(p.a12_magnitude), md(p.hedges_g)});
  }
  out += "\nWelch p-values use the unrounded Welch-Satterthwaite df.\n";
  return out + notes_markdown(r.notes);
}

// ------------------------------------------------------------------------ series

Json series_json(const std::string& label, const stats::SeriesResult& r) {
  Json j;
  j["source"] = label;
  j["n"] = r.n;
  j["mean"] = r.mean;
  j["lag1_autocorrelation"] = num(r.lag1_autocorrelation);
  j["effective_sample_size"] = num(r.effective_sample_size);
  j["notes"] = notes_json(r.notes);
  return j;
}

std::string series_markdown(const std::string& label, const stats::SeriesResult& r) {
  std::string out = "## Series " + label + "\n\n" + header({"", "value"});
  out += row({"n", std::to_string(r.n)});
  out += row({"mean", md(r.mean)});
  out += row({"lag-1 autocorrelation r1", md(r.lag1_autocorrelation)});
  out += row({"effective sample size n (1 - r1) / (1 + r1)", md(r.effective_sample_size)});
  if (r.effective_sample_size && *r.effective_sample_size < 0.5 * static_cast<double>(r.n)) {
    out += "\n**Warning**: these " + std::to_string(r.n) +
           " points are strongly autocorrelated and carry about as much information about the "
           "mean as " +
           md(*r.effective_sample_size) +
           " independent ones. Do not feed them to a t-test as if they were independent "
           "samples; compare per-run values instead (one number per run).\n";
  }
  return out + notes_markdown(r.notes);
}

// ------------------------------------------------------------------------ power

Json power_json(const stats::PowerAnalysis& a, const std::optional<PowerSimulationRun>& sim) {
  const bool welch = a.test == stats::PowerTest::Welch;
  Json j;
  j["test"] = stats::to_string(a.test);
  j["alpha"] = a.options.alpha;
  j["pairs"] = a.options.pairs;
  j["alpha_per_comparison"] = a.alpha_per_comparison;
  j["power"] = a.options.power;
  j["solved_for"] = a.solve_for_runs ? "runs" : "effect";
  j["effect_measure"] = welch ? "cohen_d" : "a12";
  j["effect"] = a.effect;
  j["effect_low"] = !welch && !a.solve_for_runs ? Json(a.effect_low) : Json(nullptr);
  j["exact_runs"] = a.exact_runs;
  j["runs"] = a.runs;
  if (sim) {
    const auto& r = sim->result;
    j["simulation"] = {{"seed", sim->seed},
                       {"replicates", r.replicates},
                       {"runs", r.runs},
                       {"a12", r.a12},
                       {"shift_d", r.shift_d},
                       {"alpha", r.alpha},
                       {"rejections", r.rejections},
                       {"power", r.power},
                       {"standard_error", r.standard_error}};
  } else {
    j["simulation"] = nullptr;
  }
  j["notes"] = notes_json(a.notes);
  return j;
}

std::string power_markdown(const stats::PowerAnalysis& a,
                           const std::optional<PowerSimulationRun>& sim) {
  const bool welch = a.test == stats::PowerTest::Welch;
  const std::string measure = welch ? "Cohen's d" : "A12";
  std::string out =
      fmt::format("## Power analysis: {}\n\n", welch ? "Welch t-test" : "Mann-Whitney U");
  out += header({"", "value"});
  out += row({"test", welch ? "two-sided two-sample t, noncentral t (equal runs and variances)"
                            : "two-sided Mann-Whitney U, Noether's formula"});
  out += row({"alpha", md(a.options.alpha)});
  out += row({"pairs", std::to_string(a.options.pairs)});
  out += row({"alpha per comparison (alpha / pairs)", md(a.alpha_per_comparison)});
  out += row({"power", md(a.options.power)});
  if (a.solve_for_runs) {
    out += row({measure, md(a.effect)});
    out += row({"runs per group (exact n)", fmt::format("{:.2f}", a.exact_runs)});
    out += row({"runs per group to use", std::to_string(a.runs)});
  } else {
    out += row({"runs per group", std::to_string(a.runs)});
    out += row({"smallest detectable " + measure,
                welch            ? fmt::format("{:.4f}", a.effect)
                : a.effect < 1.0 ? fmt::format(">= {:.4f} or <= {:.4f}", a.effect, a.effect_low)
                                 : std::string("none in (0, 1)")});
  }
  if (sim) {
    const auto& r = sim->result;
    out += "\n### Monte Carlo check of the Mann-Whitney test\n\n" + header({"", "value"});
    out += row({"replicates", std::to_string(r.replicates)});
    out += row({"seed", std::to_string(sim->seed)});
    out += row({"runs per group", std::to_string(r.runs)});
    out += row({"A12", md(r.a12)});
    out += row({"normal shift d = sqrt(2) Phi^-1(A12)", md(r.shift_d)});
    out += row({"rejections (p <= alpha per comparison)", std::to_string(r.rejections)});
    out += row({"simulated power",
                fmt::format("{} (standard error {:.4f})", md(r.power), r.standard_error)});
  }
  return out + notes_markdown(a.notes);
}

// ------------------------------------------------------------------------ verify-paper

Json paper_json(const stats::PaperVerification& v) {
  Json j;
  j["ok"] = v.ok;
  j["checks"] = Json::array();
  for (const auto& c : v.checks) {
    Json jc;
    jc["table"] = c.table;
    jc["quantity"] = c.quantity;
    jc["printed"] = c.printed;
    jc["recomputed"] = c.recomputed_value ? Json(*c.recomputed_value) : Json(c.recomputed);
    jc["difference"] = num(c.difference);
    jc["tolerance"] = num(c.tolerance);
    jc["status"] = stats::to_string(c.status);
    jc["comment"] = c.comment;
    j["checks"].push_back(jc);
  }
  j["notes"] = notes_json(v.notes);
  return j;
}

std::string paper_markdown(const stats::PaperVerification& v) {
  std::string out;
  int table = 0;
  for (const auto& c : v.checks) {
    if (c.table != table) {
      table = c.table;
      out +=
          "\n## Table " + std::to_string(table) + "\n\n" +
          header({"row", "printed", "recomputed", "difference", "tolerance", "status", "comment"});
    }
    out += row({c.quantity, c.printed, c.recomputed,
                c.difference ? fmt::format("{:.3g}", *c.difference) : "",
                c.tolerance ? fmt::format("{:.3g}", *c.tolerance) : "", stats::to_string(c.status),
                c.comment});
  }
  out += "\n**" + std::string(v.ok ? "All printed values are reproduced" : "MISMATCH") +
         "** (known differences are the spreadsheet's t critical values).\n";
  return "# The paper's Tables 2-4 recomputed from their summary statistics\n" + out +
         notes_markdown(v.notes);
}

std::string paper_csv(const stats::PaperVerification& v) {
  std::string out = "table,quantity,printed,recomputed,difference,tolerance,status,comment\n";
  for (const auto& c : v.checks) {
    out += std::to_string(c.table) + "," + csv_field(c.quantity) + "," + csv_field(c.printed) +
           "," + (c.recomputed_value ? Json(*c.recomputed_value).dump() : csv_field(c.recomputed)) +
           "," + (c.difference ? Json(*c.difference).dump() : "") + "," +
           (c.tolerance ? Json(*c.tolerance).dump() : "") + "," + stats::to_string(c.status) + "," +
           csv_field(c.comment) + "\n";
  }
  return out;
}

}  // namespace mightysim::cli::stats_output
