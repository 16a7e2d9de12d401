#include "superclothoid/study/common.h"

#include <time.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

void runParallel(const std::vector<std::function<void()>>& jobs, int threads) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failureMutex;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs.size()) return;
      try {
        jobs[i]();
      } catch (...) {
        std::lock_guard<std::mutex> lock(failureMutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  const int n = std::max(1, threads);
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

const std::vector<RodModel>& allModels() {
  static const std::vector<RodModel> models = {RodModel::SuperClothoid, RodModel::SuperCircle,
                                               RodModel::RigidChain};
  return models;
}

std::string modelKey(RodModel model) { return std::string(rodModelName(model)); }

int minimumElements(RodModel model) { return model == RodModel::RigidChain ? 2 : 1; }

AngleBasisCurve straightCurve(RodModel model, int elements, double length) {
  const CurveModel curveModel = toCurveModel(model);
  std::vector<double> lengths(static_cast<std::size_t>(elements), length / elements);
  std::vector<double> coordinates(coordinateCount(curveModel, lengths.size()), 0.0);
  return AngleBasisCurve(curveModel, Vec2(0.0, 0.0), 0.0, std::move(lengths),
                         std::move(coordinates));
}

Rod makeCantilever(RodModel model, int elements, double length, const Material& material,
                   const QuadratureRule& rule) {
  return Rod(std::string(rodModelName(model)), model, straightCurve(model, elements, length),
             material, LeftEnd{}, rule);
}

double rmsPointDistance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (a.size() != b.size() || a.empty()) throw std::invalid_argument("rmsPointDistance: sizes");
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]).squaredNorm();
  return std::sqrt(sum / double(a.size()));
}

double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace sc::study
