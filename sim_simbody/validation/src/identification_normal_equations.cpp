#include "identification_normal_equations.hpp"

#include <cmath>

namespace purkinje::sim {
namespace {

using Eigen::Index;

// Joint j's compact columns that take part at one width, and where each sits in x.
struct Selection {
  std::vector<Index> compact, full;
};

Selection select(const Layout& layout, std::size_t j, std::size_t width) {
  Selection s;
  const std::size_t inertial = kParametersPerLink * (layout.dof - j);
  for (std::size_t c = 0; c < inertial; ++c) {
    s.compact.push_back(static_cast<Index>(c));
    s.full.push_back(static_cast<Index>(kParametersPerLink * j + c));
  }
  const std::size_t picked[kFrictionTerms] = {inertial, inertial + 1, inertial + 2 + width};
  for (std::size_t t = 0; t < kFrictionTerms; ++t) {
    s.compact.push_back(static_cast<Index>(picked[t]));
    s.full.push_back(static_cast<Index>(layout.friction(j, t)));
  }
  return s;
}

// Rows gathered per joint and folded into the segment's Gram matrices a block at a time.
class RowBlocks {
 public:
  RowBlocks(const Layout& layout) : layout_(layout) {
    for (std::size_t j = 0; j < layout.dof; ++j) {
      rows_.emplace_back(kBlock, static_cast<Index>(layout.compact_size(j)));
      targets_.emplace_back(kBlock);
    }
  }

  double* row(std::size_t j) { return &rows_[j](filled_, 0); }
  void set_target(std::size_t j, double y) { targets_[j][filled_] = y; }
  void commit(SegmentGram& gram) {
    if (++filled_ == kBlock) flush(gram);
  }

  void flush(SegmentGram& gram) {
    for (std::size_t j = 0; j < layout_.dof && filled_ > 0; ++j) {
      const auto A = rows_[j].topRows(filled_);
      JointGram& g = gram[j];
      g.G.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose());
      g.b += A.transpose() * targets_[j].head(filled_);
      g.yy += targets_[j].head(filled_).squaredNorm();
      g.rows += static_cast<std::size_t>(filled_);
    }
    filled_ = 0;
  }

 private:
  static constexpr Index kBlock = 256;
  const Layout& layout_;
  // Row-major, so a row is contiguous for the writer.
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> rows_;
  std::vector<Eigen::VectorXd> targets_;
  Index filled_ = 0;
};

SegmentGram empty_segment(const Layout& layout) {
  SegmentGram s(layout.dof);
  for (std::size_t j = 0; j < layout.dof; ++j) {
    const auto n = static_cast<Index>(layout.compact_size(j));
    s[j].G = Eigen::MatrixXd::Zero(n, n);
    s[j].b = Eigen::VectorXd::Zero(n);
  }
  return s;
}

}  // namespace

WeightedSystem& WeightedSystem::operator+=(const WeightedSystem& o) {
  H += o.H;
  g += o.g;
  c += o.c;
  return *this;
}

WeightedSystem& WeightedSystem::operator-=(const WeightedSystem& o) {
  H -= o.H;
  g -= o.g;
  c -= o.c;
  return *this;
}

std::vector<SegmentGram> accumulate_normal_equations(const Layout& layout, const Chain& chain,
                                                     const std::vector<Eigen::Matrix<double, 10, 10>>& to_standard,
                                                     const ArmModel& spring_model,
                                                     const std::vector<MotionSamples>& samples,
                                                     std::size_t segments_per_file,
                                                     const std::vector<double>& widths_rad_s) {
  const std::size_t n = layout.dof, cols = layout.inertial();
  const DynamicsRegressor regressor(chain);
  std::vector<double> Y(n * cols);
  std::vector<SegmentGram> segments;
  RowBlocks blocks(layout);
  for (const MotionSamples& m : samples) {
    const std::size_t count = m.q.size();
    for (std::size_t piece = 0; piece < segments_per_file; ++piece) {
      segments.push_back(empty_segment(layout));
      SegmentGram& gram = segments.back();
      for (std::size_t k = piece * count / segments_per_file; k < (piece + 1) * count / segments_per_file; ++k) {
        regressor.evaluate(m.q[k], m.qdot[k], m.qddot[k], Y.data());
        const JointVector assist = spring_model.assist_torque_nm(m.q[k]);
        for (std::size_t j = 0; j < n; ++j) {
          double* row = blocks.row(j);
          for (std::size_t i = j; i < n; ++i) {
            const Eigen::Map<const Eigen::Matrix<double, 1, 10>> y_std(Y.data() + j * cols + kParametersPerLink * i);
            Eigen::Map<Eigen::Matrix<double, 1, 10>>(row + kParametersPerLink * (i - j)) = y_std * to_standard[i];
          }
          double* friction = row + kParametersPerLink * (n - j);
          const double qdot = m.qdot[k][j];
          friction[0] = qdot;
          friction[1] = 1.0;
          for (std::size_t w = 0; w < widths_rad_s.size(); ++w) friction[2 + w] = std::tanh(qdot / widths_rad_s[w]);
          blocks.set_target(j, m.torque[k][j] + assist[j]);
        }
        blocks.commit(gram);
      }
      blocks.flush(gram);
    }
  }
  return segments;
}

WeightedSystem weighted_system(const Layout& layout, const std::vector<const SegmentGram*>& segments,
                               const std::vector<double>& weights, std::size_t width) {
  const auto p = static_cast<Index>(layout.size());
  WeightedSystem out{Eigen::MatrixXd::Zero(p, p), Eigen::VectorXd::Zero(p), 0.0};
  for (std::size_t j = 0; j < layout.dof; ++j) {
    const Selection s = select(layout, j, width);
    for (const SegmentGram* segment : segments) {
      const JointGram& g = (*segment)[j];
      const Eigen::MatrixXd full = g.G.selfadjointView<Eigen::Lower>();
      out.H(s.full, s.full) += weights[j] * full(s.compact, s.compact);
      out.g(s.full) += weights[j] * g.b(s.compact);
      out.c += weights[j] * g.yy;
    }
  }
  return out;
}

double joint_residual_sq(const Layout& layout, const JointGram& g, std::size_t joint, std::size_t width,
                         const Eigen::VectorXd& x) {
  const Selection s = select(layout, joint, width);
  const Eigen::VectorXd xs = x(s.full);
  const Eigen::MatrixXd full = g.G.selfadjointView<Eigen::Lower>();
  return xs.dot(full(s.compact, s.compact) * xs) - 2.0 * g.b(s.compact).dot(xs) + g.yy;
}

}  // namespace purkinje::sim
