#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace slung {

/// A sampled vector signal: sample times and one row of `width` values per sample.
/// Recorded by VectorLogSink; read by analysis/ (metrics, CSV, plots).
class TimeSeries {
 public:
  TimeSeries() = default;
  explicit TimeSeries(int width, std::vector<std::string> labels = {});

  int width() const { return width_; }
  int size() const { return static_cast<int>(times_.size()); }
  bool empty() const { return times_.empty(); }
  const std::vector<std::string>& labels() const { return labels_; }
  /// Index of the column labelled `label`; throws std::out_of_range naming it if absent.
  int ColumnIndex(const std::string& label) const;

  void Reserve(int samples);
  /// Appends a sample; `t` must not decrease and `value` must have `width()` entries.
  void Append(double t, const Eigen::Ref<const Eigen::VectorXd>& value);
  void Clear();

  double time(int k) const { return times_[k]; }
  double value(int k, int column) const { return data_[static_cast<size_t>(k) * width_ + column]; }
  Eigen::VectorXd row(int k) const;
  const std::vector<double>& times() const { return times_; }
  /// Every sample's values, row-major: value(k, c) is values()[k * width() + c].
  const std::vector<double>& values() const { return data_; }
  /// One channel over all samples.
  Eigen::VectorXd Column(int column) const;
  Eigen::VectorXd Column(const std::string& label) const { return Column(ColumnIndex(label)); }

 private:
  int width_ = 0;
  std::vector<std::string> labels_;
  std::vector<double> times_;
  std::vector<double> data_;
};

}  // namespace slung
