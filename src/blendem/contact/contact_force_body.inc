// The body of contact_force (contact_law.hpp), the one source of the
// spring–dashpot with its tangential spring and Coulomb slider. It is
// included, not called, in the SIMD pair loop (integrate/pair_slice.cpp):
// OpenMP lowers an `omp simd` loop before anything is inlined, and this body
// as a call there, inlined later, left GCC 12 unable to vectorise the loop
// (the pair phase 3× slower). Both places compile this same text.
// In:  c (ContactCoefficients), friction, fn_floor, overlap, nx ny nz (the
//      unit normal), gx gy gz (the contact point's relative velocity), dt,
//      t0x t0y t0z (last step's spring), add_cohesion, cohesion.
// Out: fn (the signed normal magnitude), ftx fty ftz (the tangential force),
//      sx sy sz (this step's spring), with the working values below.
const double vn = gx * nx + gy * ny + gz * nz;
const double vtx = gx - vn * nx, vty = gy - vn * ny, vtz = gz - vn * nz;
double fn = c.kn * overlap - c.gn * vn;
fn = fn < fn_floor ? fn_floor : fn;
if (add_cohesion) fn += cohesion;

// Turn the spring into the current tangent plane, keeping its length, so that
// a contact that rolls round the particle does not lose or gain stored energy.
const double old_length2 = t0x * t0x + t0y * t0y + t0z * t0z;
const double tn = t0x * nx + t0y * ny + t0z * nz;
double sx = t0x - tn * nx, sy = t0y - tn * ny, sz = t0z - tn * nz;
const double new_length2 = sx * sx + sy * sy + sz * sz;
const double root = std::sqrt(old_length2 / new_length2);
const double rescale = ((old_length2 > 0) & (new_length2 > 0)) ? root : 1.0;
sx = rescale * sx, sy = rescale * sy, sz = rescale * sz;
sx += dt * vtx, sy += dt * vty, sz += dt * vtz;

const double mk = -c.kt;
double ftx = mk * sx - c.gt * vtx, fty = mk * sy - c.gt * vty, ftz = mk * sz - c.gt * vtz;
const double ft_limit = friction * std::fabs(fn);
const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
// Sliding: keep the direction, cap the length, and reset the spring so that
// it agrees with the capped force (the slider of Eq. 4).
const bool sliding = ft2 > ft_limit * ft_limit;
const double cap = ft_limit / std::sqrt(ft2);
const double cx = cap * ftx, cy = cap * fty, cz = cap * ftz;
const double back = -1.0 / c.kt;
ftx = sliding ? cx : ftx, fty = sliding ? cy : fty, ftz = sliding ? cz : ftz;
sx = sliding ? back * (cx + c.gt * vtx) : sx;
sy = sliding ? back * (cy + c.gt * vty) : sy;
sz = sliding ? back * (cz + c.gt * vtz) : sz;
