#pragma once
/// @file
/// Padding tables for `crashreel padding --table`: one pad a row,
///   name,stiffness_lb/in,thickness_in
/// `name` optional (rows are numbered otherwise); stiffness in N/m, N/mm, kN/m or lb/in;
/// thickness in m, mm, cm, in or ft. Converted to N/m and m. Errors "file:line: message".

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace crashreel {

struct PaddingRow {
  std::string name;
  double stiffness = 0;  ///< N/m
  double thickness = 0;  ///< m
  int line = 0;
};

/// N/m per unit for "N/m", "N/mm", "kN/m", "lb/in"; 0 for anything else.
double StiffnessToNewtonsPerMetre(std::string_view unit);
inline constexpr std::string_view kStiffnessUnitNames = "N/m, N/mm, kN/m, lb/in";

std::vector<PaddingRow> ParsePaddingCsv(std::string_view text, const std::string& file);
std::vector<PaddingRow> ReadPaddingCsv(const std::filesystem::path& path);

}  // namespace crashreel
