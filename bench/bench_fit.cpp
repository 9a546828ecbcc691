// Identification on a 10 s log at 2 ms (5001 samples, the excite_ideal config), and on five real
// recordings of the double pendulum in data/double_pendulum_c0 (as `passivearm fit --params
// base` does it: the standard set, entries the data cannot separate kept at the lab model's
// values): the equation-error fit (filtering, regressor rows, Ceres, covariance) and the
// output-error fit (multiple shooting from the equation-error estimate). Each equation-error row
// reports its ratio to an ordinary least-squares solve of the same rows for the same entries, as
// a user writes it with Eigen (plain_ls_over_ours); each output-error row on a log of up to 25 s
// to Ceres' dense QR of the whole Jacobian on the same problem (dense_qr_over_ours), the solver
// the issue found.
#include <benchmark/benchmark.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "paired_timing.hpp"
#include "passivearm/experiments/experiment.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/csv_log.hpp"
#include "passivearm/experiments/log_conversion.hpp"
#include "passivearm/experiments/reproduce.hpp"
#include "passivearm/identification/output_error.hpp"
#include "passivearm/identification/regression_rows.hpp"

namespace passivearm::identification {
namespace {

// The excite_ideal log, `duration` seconds long (0: as shipped, 10 s).
std::vector<IdentificationLog> Log(double duration = 0.0) {
  experiments::LoadedConfig lc =
      experiments::LoadExperimentFile(experiments::DefaultConfigsDir() + "/excite_ideal.yaml");
  if (duration > 0.0) lc.config.duration = duration;
  experiments::Experiment e(lc.config, lc.source);
  Recording rec;
  e.Run(rec);
  return {experiments::ToIdentificationLog(rec, "excite_ideal")};
}

// The peer: the rows as the fit builds them (filtered, the same kinds), the entries not in
// `o.free` held at `values`, the free ones by a column-pivoting QR. The whole vector back.
Eigen::VectorXd PlainLeastSquares(const Model& model, const Parametrization& set,
                                  const Eigen::VectorXd& values,
                                  const std::vector<IdentificationLog>& logs,
                                  const EquationErrorOptions& o) {
  const RegressionRows rows = BuildRegressionRows(model, set, logs, o.filter, {}, o.passive_rows);
  Eigen::MatrixXd A(rows.rows(), static_cast<Eigen::Index>(o.free.size()));
  Eigen::VectorXd b = rows.b, full = values;
  std::vector<bool> is_free(set.names.size(), false);
  for (size_t k = 0; k < o.free.size(); ++k) {
    const int j = set.IndexOf(o.free[k]);
    is_free[j] = true;
    A.col(static_cast<Eigen::Index>(k)) = rows.A.col(j);
  }
  for (size_t j = 0; j < is_free.size(); ++j)
    if (!is_free[j]) b -= rows.A.col(static_cast<Eigen::Index>(j)) * values[j];
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  for (size_t k = 0; k < o.free.size(); ++k) full[set.IndexOf(o.free[k])] = x[k];
  return full;
}

// Our fit against the peer, 5 pairs timed back to back (paired_timing.hpp), and the largest
// relative difference of their free entries (for the noise-free log near rounding, for real
// recordings what the weighting, bounds and priors change).
void ReportPlainLeastSquares(benchmark::State& state, const Model& model,
                             const Parametrization& set, const Eigen::VectorXd& values,
                             const std::vector<IdentificationLog>& logs,
                             const EquationErrorOptions& o) {
  FitResult ours;
  Eigen::VectorXd peer;
  const bench::PairedTimes t = bench::TimePairs(
      5, [&] { ours = FitEquationError(model, set, values, logs, o); },
      [&] { peer = PlainLeastSquares(model, set, values, logs, o); });
  double difference = 0.0;
  for (const std::string& name : o.free) {
    const int j = set.IndexOf(name);
    difference = std::max(difference, std::abs(ours.full[j] - peer[j]) / std::abs(peer[j]));
  }
  state.counters["plain_ls_over_ours"] = t.ratio;
  state.counters["plain_ls_ms"] = t.peer * 1e3;
  state.counters["plain_ls_difference"] = difference;
}

void BM_EquationError10s(benchmark::State& state) {
  const auto logs = Log();
  const Model model = Model::FromDescription(PaperArm());
  const Parametrization set = RodStructuredSet(model);
  const Eigen::VectorXd values = RodParametersOf(PaperArm());
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  o.filter.cutoff = 30.0;
  for (auto _ : state) {
    const FitResult r = FitEquationError(model, set, values, logs, o);
    benchmark::DoNotOptimize(r.estimate.data());
  }
  ReportPlainLeastSquares(state, model, set, values, logs, o);
}

// Output error against the log's length: state.range(0) seconds (issue 17: growth <= L^1.2).
void BM_OutputError(benchmark::State& state) {
  const auto logs = Log(static_cast<double>(state.range(0)));
  const Model model = Model::FromDescription(PaperArm());
  const Parametrization set = RodStructuredSet(model);
  EquationErrorOptions o;
  o.free = {"m2", "D1", "JM1"};
  o.filter.cutoff = 30.0;
  const FitResult ee = FitEquationError(model, set, RodParametersOf(PaperArm()), logs, o);
  for (auto _ : state) {
    const FitResult r = FitOutputError(model, set, ee.full, logs, o, OutputErrorOptions{});
    benchmark::DoNotOptimize(r.estimate.data());
  }
  // The peer, Ceres' dense QR of the whole Jacobian (the covariance the same sparse QR): 3 pairs
  // up to 10 s, one at 25 s (about 2 s), none at 125 s (986 s with the dense SVD's covariance
  // when the issue measured it).
  const int seconds = static_cast<int>(state.range(0));
  if (seconds > 25) return;
  OutputErrorOptions dense;
  dense.linear_solver = OutputErrorSolver::kDenseQr;
  FitResult ours, peer;
  const bench::PairedTimes t = bench::TimePairs(
      seconds <= 10 ? 3 : 1,
      [&] { ours = FitOutputError(model, set, ee.full, logs, o, OutputErrorOptions{}); },
      [&] { peer = FitOutputError(model, set, ee.full, logs, o, dense); });
  double difference = 0.0;  // in standard deviations
  for (int k = 0; k < ours.estimate.size(); ++k)
    difference =
        std::max(difference, std::abs(ours.estimate[k] - peer.estimate[k]) / ours.stddev[k]);
  state.counters["dense_qr_over_ours"] = t.ratio;
  state.counters["dense_qr_ms"] = t.peer * 1e3;
  state.counters["dense_qr_difference_sd"] = difference;
}

const std::string kData = std::string(PASSIVEARM_SOURCE_DIR) + "/data/double_pendulum_c0/";

// Recordings 00-04 (about 20 000 samples at 2-3.5 ms) and the lab's model.
struct RealArm {
  Model model;
  Parametrization set;
  std::vector<IdentificationLog> logs;
  EquationErrorOptions options;
};

RealArm FiveRecordings() {
  RealArm a{Model::FromDescription(experiments::LoadRobotFile(kData + "lab_model.yaml").chain),
            StandardSet(2),
            {},
            {}};
  std::vector<std::string> files;
  char name[64];
  for (int r = 0; r < 5; ++r) {
    std::snprintf(name, sizeof(name), "trajectory_%02d.csv", r);
    files.push_back(kData + name);
  }
  const experiments::ImportedLog im =
      experiments::ImportCsv(files, experiments::LoadCsvMap(kData + "map.yaml"));
  a.logs = {experiments::ToIdentificationLog(im.log, "five", experiments::TorqueSource::kAuto)};
  a.options.free = a.set.names;
  const FitResult full = FitEquationError(a.model, a.set, a.model.theta(), a.logs, a.options);
  for (const std::string& d : EntriesToKeep(full.identifiability, a.options.priors))
    a.options.free.erase(std::remove(a.options.free.begin(), a.options.free.end(), d),
                         a.options.free.end());
  return a;
}

void BM_EquationErrorFiveRealRecordings(benchmark::State& state) {
  const RealArm a = FiveRecordings();
  for (auto _ : state) {
    const FitResult r = FitEquationError(a.model, a.set, a.model.theta(), a.logs, a.options);
    if (r.status != FitStatus::kOk) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.estimate.data());
  }
  state.counters["samples"] = static_cast<double>(a.logs[0].time.size());
  ReportPlainLeastSquares(state, a.model, a.set, a.model.theta(), a.logs, a.options);
}

void BM_OutputErrorFiveRealRecordings(benchmark::State& state) {
  const RealArm a = FiveRecordings();
  const FitResult ee = FitEquationError(a.model, a.set, a.model.theta(), a.logs, a.options);
  for (auto _ : state) {
    const FitResult r =
        FitOutputError(a.model, a.set, ee.full, a.logs, a.options, OutputErrorOptions{});
    state.SetLabel(ToString(r.status));  // the fit's outcome beside its time
    benchmark::DoNotOptimize(r.estimate.data());
  }
}

BENCHMARK(BM_EquationError10s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OutputError)->Unit(benchmark::kMillisecond)->Arg(10)->Iterations(3);
BENCHMARK(BM_OutputError)->Unit(benchmark::kMillisecond)->Arg(5)->Arg(25)->Arg(125)->Iterations(1);
BENCHMARK(BM_EquationErrorFiveRealRecordings)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OutputErrorFiveRealRecordings)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace passivearm::identification

BENCHMARK_MAIN();
