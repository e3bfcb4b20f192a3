#include <stdexcept>

#include <opencv2/core.hpp>

#include "io/rig_io.h"

namespace stereoped::io {
using namespace stereoped::calib;  // NOLINT(google-build-using-namespace)
namespace {

cv::Mat ReadMatrix(const cv::FileStorage& fs, const std::string& path, const std::string& key,
                   int rows, int cols_min, int cols_max) {
  const cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) throw std::invalid_argument(path + ": missing field " + key);
  // The declared shape is checked before OpenCV allocates it: a corrupt rows/cols asks for
  // gigabytes. The exact shape is checked below.
  const bool small = node.isMap() && node["rows"].isInt() && node["cols"].isInt() &&
                     static_cast<int>(node["rows"]) >= 1 && static_cast<int>(node["cols"]) >= 1 &&
                     static_cast<int>(node["rows"]) <= 16 && static_cast<int>(node["cols"]) <= 16;
  cv::Mat m;
  try {
    if (small) node >> m;
  } catch (const std::exception&) {  // cv::Exception, and std:: errors from OpenCV's parser
    m.release();
  }
  if (m.empty()) {
    throw std::invalid_argument(path + ": field " + key + " is not an OpenCV matrix (!!opencv-matrix)");
  }
  m.convertTo(m, CV_64F);
  if (m.rows == 1 && rows != 1 && m.total() == static_cast<size_t>(rows * cols_min)) {
    m = m.reshape(1, rows);
  }
  if (rows == 1 && m.cols == 1) m = m.t();
  if (m.rows != rows || m.cols < cols_min || m.cols > cols_max) {
    throw std::invalid_argument(path + ": field " + key + " is " + std::to_string(m.rows) + "x" +
                                std::to_string(m.cols) + ", expected " + std::to_string(rows) +
                                "x" + std::to_string(cols_min) +
                                (cols_max != cols_min ? "..." + std::to_string(cols_max) : ""));
  }
  if (!cv::checkRange(m)) {
    throw std::invalid_argument(path + ": field " + key + " has a NaN or Inf entry");
  }
  return m;
}

int ReadInt(const cv::FileStorage& fs, const std::string& path, const std::string& key) {
  const cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) throw std::invalid_argument(path + ": missing field " + key);
  if (!node.isInt()) throw std::invalid_argument(path + ": field " + key + " is not an integer");
  const int value = static_cast<int>(node);
  if (value <= 0) throw std::invalid_argument(path + ": field " + key + " must be > 0");
  return value;
}

}  // namespace

StereoRig ReadOpenCvYamlRig(const std::string& path) {
  const std::string text = ReadTextFile(path);
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(path + ": not a readable OpenCV YAML file (" + e.err + ")");
  } catch (const std::exception& e) {  // OpenCV's parser also throws std::length_error & co.
    throw std::invalid_argument(path + ": not a readable OpenCV YAML file (" + e.what() + ")");
  }
  if (!fs.isOpened()) throw std::invalid_argument(path + ": not a readable OpenCV YAML file");
  // fs[key] asserts (cv::Exception) on a document that is not a mapping.
  if (!fs.root().isMap()) {
    throw std::invalid_argument(path + ": not an OpenCV YAML rig (expected a mapping of image_width, "
                                "image_height, K1, D1, K2, D2, R, T)");
  }
  StereoRig rig;
  rig.source = path;
  rig.image_size = cv::Size(ReadInt(fs, path, "image_width"), ReadInt(fs, path, "image_height"));
  rig.left.K = cv::Matx33d(ReadMatrix(fs, path, "K1", 3, 3, 3));
  rig.left.D = ReadMatrix(fs, path, "D1", 1, 4, 8);
  rig.right.K = cv::Matx33d(ReadMatrix(fs, path, "K2", 3, 3, 3));
  rig.right.D = ReadMatrix(fs, path, "D2", 1, 4, 8);
  rig.R = cv::Matx33d(ReadMatrix(fs, path, "R", 3, 3, 3));
  const cv::Mat T = ReadMatrix(fs, path, "T", 3, 1, 1);
  rig.t = cv::Vec3d(T.at<double>(0), T.at<double>(1), T.at<double>(2));
  CheckRig(rig);
  return rig;
}

std::string OpenCvYamlRigText(const StereoRig& rig) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs.writeComment("stereoped stereo rig: x_right = R * x_left + T (metres)");
  fs << "image_width" << rig.image_size.width << "image_height" << rig.image_size.height;
  fs << "K1" << cv::Mat(rig.left.K) << "D1" << rig.left.D;
  fs << "K2" << cv::Mat(rig.right.K) << "D2" << rig.right.D;
  fs << "R" << cv::Mat(rig.R) << "T" << cv::Mat(rig.t);
  return fs.releaseAndGetString();
}

}  // namespace stereoped::io
