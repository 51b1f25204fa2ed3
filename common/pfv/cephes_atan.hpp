// The constants of upper_atan2 (pore_geometry.cpp; Cephes' atan, S. L. Moshier), shared
// with its lane version in cell_volume_batch_kernel.hpp. Constants only: the AVX2 files
// include this and nothing else of the pore geometry.
#pragma once

namespace gouge::pfv::cephes_atan {
inline constexpr double kP[5] = {-8.750608600031904122785e-1, -1.615753718733365076637e1,
                                 -7.500855792314704667340e1, -1.228866684490136173410e2,
                                 -6.485021904942025371773e1};
inline constexpr double kQ[5] = {2.485846490142306297962e1, 1.650270098316988542046e2,
                                 4.328810604912902668951e2, 4.853903996359136964868e2,
                                 1.945506571482613964425e2};
inline constexpr double kTanPi8 = 0.41421356237309504880;
inline constexpr double kPi = 3.14159265358979323846;
} // namespace gouge::pfv::cephes_atan
