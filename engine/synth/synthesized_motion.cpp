#include "engine/synth/synthesized_motion.hpp"

#include <stdexcept>
#include <string>

namespace mv {

Eigen::RowVectorXf mean_pose(const std::vector<const Motion*>& streams, const std::vector<int>& first_frames) {
  if (streams.empty() || streams.size() != first_frames.size()) throw std::invalid_argument("mean_pose: no streams");
  Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(streams[0]->skeleton.channel_count());
  double count = 0;
  for (std::size_t i = 0; i < streams.size(); ++i) {
    const Motion& m = *streams[i];
    if (m.frames.cols() != sum.size()) throw std::invalid_argument("mean_pose: streams differ in channel count");
    const Eigen::Index n = m.frame_count() - first_frames[i];
    sum += m.frames.bottomRows(n).cast<double>().colwise().sum();
    count += static_cast<double>(n);
  }
  return (sum / std::max(count, 1.0)).cast<float>();
}

Motion synthesized_motion(const Skeleton& skeleton, const std::vector<int>& dof_columns,
                          const Eigen::RowVectorXf& base_pose, const Eigen::MatrixXd& dof_frames, double fps) {
  if (static_cast<Eigen::Index>(dof_columns.size()) != dof_frames.cols() || base_pose.size() != skeleton.channel_count()) {
    throw std::invalid_argument("synthesized_motion: expected " + std::to_string(dof_columns.size()) + " DOF columns and a " +
                                std::to_string(skeleton.channel_count()) + "-channel base pose; got " +
                                std::to_string(dof_frames.cols()) + " and " + std::to_string(base_pose.size()));
  }
  Motion motion;
  motion.skeleton = skeleton;
  motion.frame_time_s = 1.0 / fps;
  motion.frames = base_pose.replicate(dof_frames.rows(), 1);
  for (std::size_t d = 0; d < dof_columns.size(); ++d) {
    motion.frames.col(dof_columns[d]) = dof_frames.col(static_cast<Eigen::Index>(d)).cast<float>();
  }
  return motion;
}

}  // namespace mv
