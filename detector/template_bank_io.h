#pragma once
// The template bank file: one versioned YAML format for every kind, read and written with
// yaml-cpp (templates stored as OpenCV base64 matrices, so OpenCV can still read a bank), and the
// predecessor's 150x150 template YAML as a single-kind bank.

#include <string>

#include "detector/template_bank.h"

namespace stereoped::detector {

std::string TemplateBankText(const TemplateBank& bank);
// Throw std::invalid_argument naming the file and the problem: missing, truncated, wrong
// version, wrong kind, wrong sizes.
TemplateBank ParseTemplateBank(const std::string& text, const std::string& source);
TemplateBank ReadTemplateBank(const std::string& path);

// `upper_body_detector: {x_size, y_size, upper_body_template: [x_size * y_size floats]}`.
TemplateBank ReadPredecessorTemplate(const std::string& path);

// Either format, told apart by the file's content.
TemplateBank ReadAnyTemplateBank(const std::string& path);

}  // namespace stereoped::detector
