#pragma once
// labels.bin (BLNDLABL v1, docs/FORMATS.md): each bead's A/B label for the
// three median-plane classifications, by stable id, written once at t = 0.
#include <string>

#include "blendem/fill/bed_report.hpp"
#include "blendem/fill/median_labels.hpp"

namespace blendem {

void write_labels(const std::string& path, const BedLabels& labels);
BedLabels read_labels(const std::string& path);  // InputError naming the file when damaged

}  // namespace blendem
