#pragma once
// Seat lists: a CSV file with a header line naming its columns, one seat a
// line. Columns x and y are required, z is optional (0 when absent); others
// (the stadium's block,row,seat) are ignored.
//
//   x,y,z,block,row,seat
//   -55.550,40.225,0.000,1,1,1

#include "throng/core/vec.hpp"

#include <filesystem>
#include <vector>

namespace throng::scenario {

// Seat positions in file order [m]. Throws InputError naming the file and
// line for a missing or empty file, a header without x or y, a line with the
// wrong number of fields or a field that is not a finite number.
std::vector<Vec3> read_seats(const std::filesystem::path& path);

}  // namespace throng::scenario
