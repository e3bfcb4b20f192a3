#include "training/run_records.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace stereoped::training {

std::vector<RecordedFrame> ReadRunRecords(const std::string& run_dir) {
  const std::string path = (std::filesystem::path(run_dir) / "detections.jsonl").string();
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": missing or unreadable (not a run folder?)");
  std::vector<RecordedFrame> frames;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(number);
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      RecordedFrame f;
      f.name = j.at("frame").get<std::string>();
      f.index = j.at("index").get<int>();
      f.left_image = j.at("left_image").get<std::string>();
      for (const nlohmann::json& c : j.at("candidates").at("all")) {
        RecordedCandidate rc;
        const std::vector<double> b = c.at("box").get<std::vector<double>>();
        if (b.size() != 4) throw std::invalid_argument("a box needs 4 numbers");
        rc.box = cv::Rect2d(b[0], b[1], b[2] - b[0], b[3] - b[1]);
        rc.source = c.at("source").get<std::string>();
        rc.depth_score = c.at("depth_score").get<double>();
        rc.appearance_score =
            c.at("appearance_score").is_null() ? -1.0 : c.at("appearance_score").get<double>();
        rc.decided_by = c.at("decided_by").get<std::string>();
        rc.score = c.at("score").get<double>();
        if (c.contains("verifier_box") && !c.at("verifier_box").is_null()) {
          const std::vector<double> v = c.at("verifier_box").get<std::vector<double>>();
          if (v.size() != 4) throw std::invalid_argument("a verifier_box needs 4 numbers");
          rc.verifier_box = cv::Rect2d(v[0], v[1], v[2] - v[0], v[3] - v[1]);
        }
        if (c.contains("hog_score") && !c.at("hog_score").is_null()) {
          rc.hog_score = c.at("hog_score").get<double>();
        }
        f.candidates.push_back(rc);
      }
      frames.push_back(std::move(f));
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument(where + ": not a stereoped frame record (" + e.what() + ")");
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
  }
  if (frames.empty()) throw std::invalid_argument(path + ": no frame records");
  return frames;
}

}  // namespace stereoped::training
