#include "groundplane/structure_labeler.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/grid_filters.h"
#include "common/options_check.h"

namespace stereoped::groundplane {
namespace {

enum Band { kGroundBand = 0, kObjectBand = 1, kFreeBand = 2, kElevatedBand = 3, kNoBand = 4 };

}  // namespace

void StructureLabelerOptions::Check() const {
  const common::Violation violated("StructureLabelerOptions");
  if (!(cell_m > 0)) violated("cell_m", cell_m, "> 0");
  if (!(grid_half_width_m > 0)) violated("grid_half_width_m", grid_half_width_m, "> 0");
  if (!(grid_depth_m > 0)) violated("grid_depth_m", grid_depth_m, "> 0");
  if ((grid_half_width_m * 2 / cell_m) * (grid_depth_m / cell_m) > 4e7) {
    violated("cell_m", cell_m, "a grid of at most 4e7 cells");
  }
  if (!(ground_max_m > 0 && object_max_m > ground_max_m && free_space_max_m > object_max_m &&
        elevated_max_m > free_space_max_m)) {
    violated("object_max_m", object_max_m,
             "0 < ground_max_m < object_max_m < free_space_max_m < elevated_max_m");
  }
  if (!(min_band_area_m2 > 0)) violated("min_band_area_m2", min_band_area_m2, "> 0");
  if (point_stride_px < 1) violated("point_stride_px", point_stride_px, ">= 1");
}

StructureLabeler::StructureLabeler(const StructureLabelerOptions& options) : options_(options) {
  options_.Check();
  cells_x_ = static_cast<int>(std::ceil(2 * options_.grid_half_width_m / options_.cell_m));
  cells_z_ = static_cast<int>(std::ceil(options_.grid_depth_m / options_.cell_m));
}

void StructureLabeler::Label(const StructureLabelingInput& input, StructureLabelingResult* result) {
  LabelInto(input, &scratch_, result);
}

StructureLabelingResult StructureLabeler::Label(const StructureLabelingInput& input) const {
  StructureLabelingResult result;
  Scratch scratch;
  LabelInto(input, &scratch, &result);
  return result;
}

void StructureLabeler::LabelInto(const StructureLabelingInput& input, Scratch* scratch,
                                 StructureLabelingResult* result_out) const {
  StructureLabelingResult& result = *result_out;
  const int stride = options_.point_stride_px;
  result.stride = stride;
  result.object_points.clear();
  result.elevated_cells = result.object_cells = 0;
  result.success = false;
  if (input.points.empty() || input.points.type() != CV_32FC3) {
    result.pixel_labels = cv::Mat();
    result.cell_labels = cv::Mat();
    return;
  }
  if (!(input.f_px > 0)) {
    throw std::invalid_argument(
        "structure labelling: f_px must be > 0 (the rectified focal length), got " +
        std::to_string(input.f_px));
  }
  const int rows = (input.points.rows + stride - 1) / stride;
  const int cols = (input.points.cols + stride - 1) / stride;
  result.pixel_labels.create(rows, cols, CV_8U);
  common::Fill<uchar>(&result.pixel_labels, 0);
  // Per sampled pixel: its band and cell (-1 outside); then per cell the band areas.
  cv::Mat& band_of = scratch->band_of;
  cv::Mat& cell_of = scratch->cell_of;
  band_of.create(rows, cols, CV_8U);
  common::Fill<uchar>(&band_of, kNoBand);
  cell_of.create(rows, cols, CV_32S);
  common::Fill<int>(&cell_of, -1);
  std::vector<std::array<float, 4>>& area = scratch->area;
  area.assign(static_cast<size_t>(cells_x_) * cells_z_, {0, 0, 0, 0});
  const double f = input.f_px;
  const float area_scale = static_cast<float>(stride * stride / (f * f));
  const GroundPlane& plane = input.plane;
  const Eigen::Vector3f n = plane.normal.cast<float>();
  const float d = static_cast<float>(plane.d);
  Eigen::Vector3d ex_d, ez_d;
  plane.Axes(&ex_d, &ez_d);
  const Eigen::Vector3f ex = ex_d.cast<float>();
  const Eigen::Vector3f ez = ez_d.cast<float>();
  const float inv_cell = static_cast<float>(1.0 / options_.cell_m);
  const float x0 = static_cast<float>(options_.grid_half_width_m);
  const float limits[4] = {
      static_cast<float>(options_.ground_max_m), static_cast<float>(options_.object_max_m),
      static_cast<float>(options_.free_space_max_m), static_cast<float>(options_.elevated_max_m)};
  int on_grid = 0;
  for (int r = 0; r < rows; ++r) {
    const cv::Vec3f* row = input.points.ptr<cv::Vec3f>(r * stride);
    uchar* band_row = band_of.ptr<uchar>(r);
    int* cell_row = cell_of.ptr<int>(r);
    for (int c = 0; c < cols; ++c) {
      const cv::Vec3f& p = row[c * stride];
      if (!(p[2] > 0.0f)) continue;
      const Eigen::Vector3f point(p[0], p[1], p[2]);
      const float h = n.dot(point) + d;
      if (h > limits[3]) continue;
      const int band = h < limits[0]   ? kGroundBand
                       : h < limits[1] ? kObjectBand
                       : h < limits[2] ? kFreeBand
                                       : kElevatedBand;
      const int cx = static_cast<int>(std::floor((ex.dot(point) + x0) * inv_cell));
      const int cz = static_cast<int>(std::floor(ez.dot(point) * inv_cell));
      if (cx < 0 || cx >= cells_x_ || cz < 0 || cz >= cells_z_) continue;
      const int cell = cz * cells_x_ + cx;
      band_row[c] = static_cast<uchar>(band);
      cell_row[c] = cell;
      area[cell][band] += p[2] * p[2] * area_scale;
      ++on_grid;
    }
  }
  result.success = on_grid > 0;

  // Cell labels from the band occupancy. The free-space and elevated bands are dilated by one
  // cell: depth noise smears a wall over neighbouring cells, thinning each one's share, while a
  // person beside a wall is several cells away from it.
  cv::Mat* occupied = scratch->occupied;
  for (int band = 0; band < 4; ++band) occupied[band].create(cells_z_, cells_x_, CV_8U);
  const float min_area = static_cast<float>(options_.min_band_area_m2);
  // The grids are continuous (created here), so a cell index is also an offset into each.
  for (int cell = 0; cell < cells_x_ * cells_z_; ++cell) {
    const auto& a = area[cell];
    occupied[kGroundBand].data[cell] = a[kGroundBand] > 0;
    for (int band = kObjectBand; band <= kElevatedBand; ++band) {
      occupied[band].data[cell] = a[band] >= min_area;
    }
  }
  common::Dilate3x3(occupied[kFreeBand], &occupied[kFreeBand], &scratch->dilate_rows);
  common::Dilate3x3(occupied[kElevatedBand], &occupied[kElevatedBand], &scratch->dilate_rows);
  if (!result.cell_labels.isContinuous()) result.cell_labels.release();  // indexed by cell below
  result.cell_labels.create(cells_z_, cells_x_, CV_8U);
  for (int r = 0; r < cells_z_; ++r) {
    for (int c = 0; c < cells_x_; ++c) {
      const bool ground = occupied[kGroundBand].at<uchar>(r, c);
      const bool object = occupied[kObjectBand].at<uchar>(r, c);
      const bool free_space = occupied[kFreeBand].at<uchar>(r, c);
      const bool elevated = occupied[kElevatedBand].at<uchar>(r, c);
      StructureLabel label = StructureLabel::kUnknown;
      if (object && !(free_space && elevated)) {
        label = StructureLabel::kObject;  // a person, also under an awning (empty free space)
      } else if (object || elevated || free_space) {
        // Continuous from the object band up (a wall, a tree), or only overhead structure
        // (awning, branches).
        label = StructureLabel::kElevated;
      } else if (ground) {
        label = StructureLabel::kGround;
      }
      result.cell_labels.at<uchar>(r, c) = static_cast<uchar>(label);
      result.elevated_cells += label == StructureLabel::kElevated;
      result.object_cells += label == StructureLabel::kObject;
    }
  }

  // Pixel labels: the point's own band, except that everything in an elevated cell is elevated.
  for (int r = 0; r < rows; ++r) {
    const uchar* band_row = band_of.ptr<uchar>(r);
    const int* cell_row = cell_of.ptr<int>(r);
    uchar* labels_row = result.pixel_labels.ptr<uchar>(r);
    for (int c = 0; c < cols; ++c) {
      const int cell = cell_row[c];
      if (cell < 0) continue;
      const auto cell_label = static_cast<StructureLabel>(result.cell_labels.data[cell]);
      StructureLabel label;
      if (cell_label == StructureLabel::kElevated) {
        label = band_row[c] == kGroundBand ? StructureLabel::kGround : StructureLabel::kElevated;
      } else {
        switch (band_row[c]) {
          case kGroundBand:
            label = StructureLabel::kGround;
            break;
          case kObjectBand:
            label = cell_label == StructureLabel::kObject ? StructureLabel::kObject
                                                          : StructureLabel::kClutter;
            break;
          case kFreeBand:
            label = StructureLabel::kClutter;
            break;
          default:
            label = StructureLabel::kElevated;
            break;
        }
      }
      labels_row[c] = static_cast<uchar>(label);
      if (label == StructureLabel::kObject) {
        const cv::Vec3f& p = input.points.at<cv::Vec3f>(r * stride, c * stride);
        const Eigen::Vector3f point(p[0], p[1], p[2]);
        result.object_points.push_back({point, Eigen::Vector2f(ex.dot(point), ez.dot(point)),
                                        n.dot(point) + d, c * stride, r * stride});
      }
    }
  }
}

}  // namespace stereoped::groundplane
