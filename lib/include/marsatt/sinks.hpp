#pragma once
// Sample sinks: simulate() hands each recorded sample to a sink as it is made (the way odeint's
// observers and Basilisk's recorders work), so a run keeps in memory only what its sink keeps.
#include <vector>

#include "marsatt/mission.hpp"
#include "marsatt/reference.hpp"
#include "marsatt/tracking.hpp"
#include "marsatt/types.hpp"

namespace marsatt {

struct Sample {
  double t = 0.0;
  Mode mode = Mode::sun;
  State x = State::Zero();  ///< [sigma_BN; omega_BN_B]
  Reference ref;            ///< the mode's reference frame R at t: [RN] and N_omega_R/N
  TrackingError error;
  Vec3 u_B = Vec3::Zero();
  Vec3 H_N = Vec3::Zero();
  double T = 0.0;
  double pointing_error_deg = 0.0;  ///< principal angle of sigma_BR
};

/// Receives the samples of one run, in time order.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  /// Before the first sample: how many the run will record.
  virtual void begin(long long /*expected_samples*/) {}
  virtual void record(const Sample& s) = 0;
  /// After the last sample of a run that completed.
  virtual void finish() {}
};

/// Keeps every sample in memory (tests, the bindings, compare). Refuses runs of more than
/// max_samples up front, because memory is its limit (~280 bytes a sample).
class Recorder final : public SampleSink {
 public:
  static constexpr long long kDefaultMaxSamples = 10'000'000;  // ~2.8 GB
  explicit Recorder(long long max_samples = kDefaultMaxSamples) : max_samples_(max_samples) {}
  void begin(long long expected_samples) override;
  void record(const Sample& s) override { samples.push_back(s); }

  std::vector<Sample> samples;
  /// The sample at time t (within 1e-9 s); throws std::out_of_range when not recorded.
  const Sample& at(double t) const;

 private:
  long long max_samples_;
};

/// Passes every n-th sample on to another sink, the first and the last always.
class Decimator final : public SampleSink {
 public:
  Decimator(SampleSink& next, long long every);
  void begin(long long expected_samples) override;
  void record(const Sample& s) override;
  void finish() override;

 private:
  SampleSink& next_;
  long long every_;
  long long count_ = 0;
  bool held_ = false;  // last_ was not passed on yet
  Sample last_;
};

/// Hands each sample to several sinks.
class Fanout final : public SampleSink {
 public:
  explicit Fanout(std::vector<SampleSink*> sinks) : sinks_(std::move(sinks)) {}
  void begin(long long n) override {
    for (SampleSink* s : sinks_) s->begin(n);
  }
  void record(const Sample& x) override {
    for (SampleSink* s : sinks_) s->record(x);
  }
  void finish() override {
    for (SampleSink* s : sinks_) s->finish();
  }

 private:
  std::vector<SampleSink*> sinks_;
};

}  // namespace marsatt
