#include "ros_node/node_logic.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <stdexcept>

#include "detector/template_bank_io.h"
#include "io/data_dirs.h"
#include "io/rig_io.h"
#include "io/ros_image.h"
#include "pipeline/frame_record.h"
#include "reports/visualization.h"

namespace stereoped::ros_node {
namespace {

// A person's body as drawn: 0.6 m across, as deep.
constexpr double kBodyWidthM = 0.6;

std::string Size(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

}  // namespace

NodeLogic::NodeLogic(const NodeOptions& options) : options_(options) {
  if (options_.rig_file.empty()) throw std::invalid_argument("stereoped_node: ~rig is required");
  config_ = options_.config_file.empty() ? pipeline::PipelineConfig{}
                                         : pipeline::LoadPipelineConfig(options_.config_file);
  rig_ = io::ReadStereoRig(options_.rig_file);
  const std::string templates = options_.templates.empty()
                                    ? io::ProjectDataDir() + "/templates/weighted.yaml"
                                    : options_.templates;
  const std::string weights = options_.verifier_weights.empty()
                                  ? io::ProjectDataDir() + "/verifier/jointdeep.weights"
                                  : options_.verifier_weights;
  bank_ = detector::ReadAnyTemplateBank(templates);
  weights_ = weights;
  // A rig without an image size learns it from the first pair (as `run` does).
  if (!rig_.image_size.empty()) {
    pipeline_ = std::make_unique<pipeline::FramePipeline>(config_, rig_, bank_, weights_);
  }
}

NodeLogic::~NodeLogic() = default;

NodeOutputs NodeLogic::Process(const sensor_msgs::Image& left, const sensor_msgs::Image& right) {
  io::StereoImages images;
  std::string why;
  images.left = io::RosImageToBgr(left, &why);
  if (images.left.empty()) throw std::invalid_argument("left image: " + why);
  images.right = io::RosImageToBgr(right, &why);
  if (images.right.empty()) throw std::invalid_argument("right image: " + why);
  if (images.left.size() != images.right.size()) {
    throw std::invalid_argument("the left image is " + Size(images.left) + ", the right " +
                                Size(images.right));
  }
  if (!pipeline_) {
    calib::CheckImageSize(rig_, images.left.size(), "left image");
    rig_.image_size = images.left.size();
    pipeline_ = std::make_unique<pipeline::FramePipeline>(config_, rig_, bank_, weights_);
  }
  if (images.left.size() != rig_.image_size) {
    throw std::invalid_argument("the images are " + Size(images.left) + ", the rig " +
                                options_.rig_file + " is " + std::to_string(rig_.image_size.width) +
                                "x" + std::to_string(rig_.image_size.height));
  }
  io::FrameInfo frame;
  frame.index = frames_++;
  frame.name = "seq " + std::to_string(left.header.seq);
  frame.timestamp_s = left.header.stamp.toSec();
  frame.source_time = true;
  pipeline::FrameTime time;
  time.timestamp_s = frame.timestamp_s;
  time.source_time = true;
  const pipeline::FrameOutput& out = pipeline_->Process(images, nullptr, time);
  NodeOutputs o;
  o.people = static_cast<int>(out.detections.size());
  o.json.data = pipeline::FrameRecord(frame, out).dump();

  std_msgs::Header header = left.header;
  header.frame_id = options_.frame_id;
  visualization_msgs::Marker clear;
  clear.header = header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  o.markers.markers.push_back(clear);
  const double f_px = pipeline_->rectifier().geometry().f_px;
  const Eigen::Vector3d up = out.ground.plane.normal;  // the plane's normal points up
  for (size_t i = 0; i < out.detections.size(); ++i) {
    const pipeline::FrameDetection& d = out.detections[i];
    const double height_m = d.detection.full_body_box.height * d.detection.depth_m / f_px;
    const Eigen::Vector3d centre = d.detection.ground_point + up * (height_m / 2);
    visualization_msgs::Marker body;
    body.header = header;
    body.ns = "people";
    body.id = static_cast<int>(i);
    body.type = visualization_msgs::Marker::CUBE;
    body.action = visualization_msgs::Marker::ADD;
    body.pose.position.x = centre.x();
    body.pose.position.y = centre.y();
    body.pose.position.z = centre.z();
    // The cube's y axis (its height) along the ground's up, not the camera's -y: on a camera
    // pitched down it stands upright on the ground instead of leaning with the camera.
    const Eigen::Quaterniond upright =
        Eigen::Quaterniond::FromTwoVectors(-Eigen::Vector3d::UnitY(), up);
    body.pose.orientation.x = upright.x();
    body.pose.orientation.y = upright.y();
    body.pose.orientation.z = upright.z();
    body.pose.orientation.w = upright.w();
    body.scale.x = kBodyWidthM;
    body.scale.y = height_m;
    body.scale.z = kBodyWidthM;
    body.color.r = 0.1F;
    body.color.g = 0.8F;
    body.color.b = 0.2F;
    body.color.a = 0.5F;
    o.markers.markers.push_back(body);
    visualization_msgs::Marker label = body;
    label.ns = "scores";
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    const Eigen::Vector3d top = d.detection.ground_point + up * (height_m + 0.2);
    label.pose.position.x = top.x();
    label.pose.position.y = top.y();
    label.pose.position.z = top.z();
    label.scale.x = label.scale.y = 0;
    label.scale.z = 0.25;  // text height, metres
    label.color.r = label.color.g = label.color.b = label.color.a = 1.0F;
    label.text = (d.track_id >= 0 ? fmt::format("#{}  ", d.track_id) : std::string()) +
                 fmt::format("{:.2f}  {:.1f} m", d.detection.score, d.detection.depth_m);
    o.markers.markers.push_back(label);
    if (d.track_id < 0) continue;
    // The track's velocity over the ground: an arrow from the body's centre to where it will be
    // in one second.
    Eigen::Vector3d ex, ez;
    out.ground.plane.Axes(&ex, &ez);
    const Eigen::Vector3d v = d.ground_velocity.x() * ex + d.ground_velocity.y() * ez;
    visualization_msgs::Marker arrow;
    arrow.header = header;
    arrow.ns = "velocities";
    arrow.id = static_cast<int>(i);
    arrow.type = visualization_msgs::Marker::ARROW;
    arrow.action = visualization_msgs::Marker::ADD;
    arrow.pose.orientation.w = 1.0;
    geometry_msgs::Point from, to;
    from.x = centre.x();
    from.y = centre.y();
    from.z = centre.z();
    to.x = centre.x() + v.x();
    to.y = centre.y() + v.y();
    to.z = centre.z() + v.z();
    arrow.points = {from, to};
    arrow.scale.x = 0.05;  // shaft diameter, m
    arrow.scale.y = 0.12;  // head diameter
    arrow.scale.z = 0.15;  // head length
    arrow.color.r = 1.0F;
    arrow.color.g = 0.6F;
    arrow.color.b = 0.1F;
    arrow.color.a = 0.9F;
    o.markers.markers.push_back(arrow);
  }
  if (options_.publish_image) {
    o.annotated = io::BgrToRosImage(
        reports::DrawDetections(images.left, out.detections, out.rois_raw), left.header);
  }
  return o;
}

}  // namespace stereoped::ros_node
