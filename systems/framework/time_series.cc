#include "systems/framework/time_series.h"

#include <stdexcept>

namespace slung {

TimeSeries::TimeSeries(int width, std::vector<std::string> labels)
    : width_(width), labels_(std::move(labels)) {
  if (width < 0) throw std::invalid_argument("TimeSeries: negative width");
  if (!labels_.empty() && static_cast<int>(labels_.size()) != width) {
    throw std::invalid_argument("TimeSeries: " + std::to_string(labels_.size()) +
                                " labels for width " + std::to_string(width));
  }
}

int TimeSeries::ColumnIndex(const std::string& label) const {
  for (int i = 0; i < static_cast<int>(labels_.size()); ++i) {
    if (labels_[i] == label) return i;
  }
  throw std::out_of_range("TimeSeries: no column labelled '" + label + "'");
}

void TimeSeries::Reserve(int samples) {
  times_.reserve(samples);
  data_.reserve(static_cast<size_t>(samples) * width_);
}

void TimeSeries::Append(double t, const Eigen::Ref<const Eigen::VectorXd>& value) {
  if (value.size() != width_) {
    throw std::invalid_argument("TimeSeries::Append: value of size " +
                                std::to_string(value.size()) + ", expected " +
                                std::to_string(width_));
  }
  if (!times_.empty() && t < times_.back()) {
    throw std::invalid_argument("TimeSeries::Append: time goes backwards");
  }
  times_.push_back(t);
  data_.insert(data_.end(), value.data(), value.data() + width_);
}

void TimeSeries::Clear() {
  times_.clear();
  data_.clear();
}

Eigen::VectorXd TimeSeries::row(int k) const {
  return Eigen::Map<const Eigen::VectorXd>(data_.data() + static_cast<size_t>(k) * width_, width_);
}

Eigen::VectorXd TimeSeries::Column(int column) const {
  if (column < 0 || column >= width_) throw std::out_of_range("TimeSeries::Column: bad index");
  Eigen::VectorXd out(size());
  for (int k = 0; k < size(); ++k) out[k] = value(k, column);
  return out;
}

}  // namespace slung
