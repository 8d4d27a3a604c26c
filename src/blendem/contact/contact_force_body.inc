// The body of contact_force (contact_law.hpp), the one source of the
// spring–dashpot with its tangential spring and Coulomb slider. It is
// included, not called, in the SIMD pair loop (integrate/pair_slice.cpp):
// OpenMP lowers an `omp simd` loop before anything is inlined, and this body
// as a call there, inlined later, left GCC 12 unable to vectorise the loop
// (the pair phase 3× slower). Both places compile this same text.
// In:  c (ContactCoefficients), friction, fn_floor, overlap, nx ny nz (the
//      unit normal), gx gy gz (the contact point's relative velocity), dt,
//      t0x t0y t0z (last step's spring), add_cohesion, cohesion, liggghts
//      (LIGGGHTS 3.x's tangential choices, ContactLaw::liggghts_tangential).
// Out: fn (the signed normal magnitude), ftx fty ftz (the tangential force),
//      sx sy sz (this step's spring), with the working values below.
const double vn = gx * nx + gy * ny + gz * nz;
const double vtx = gx - vn * nx, vty = gy - vn * ny, vtz = gz - vn * nz;
double fn = c.kn * overlap - c.gn * vn;
fn = fn < fn_floor ? fn_floor : fn;
if (add_cohesion) fn += cohesion;

// Turn the spring into the current tangent plane, keeping its length, so that
// a contact that rolls round the particle does not lose or gain stored energy
// (LIGGGHTS only projects it).
const double old_length2 = t0x * t0x + t0y * t0y + t0z * t0z;
const double tn = t0x * nx + t0y * ny + t0z * nz;
double sx = t0x - tn * nx, sy = t0y - tn * ny, sz = t0z - tn * nz;
const double new_length2 = sx * sx + sy * sy + sz * sz;
const double root = std::sqrt(old_length2 / new_length2);
const double rescale = ((old_length2 > 0) & (new_length2 > 0) & !liggghts) ? root : 1.0;
sx = rescale * sx, sy = rescale * sy, sz = rescale * sz;
sx += dt * vtx, sy += dt * vty, sz += dt * vtz;

const double mk = -c.kt;
// The force tested against the Coulomb limit: spring and dashpot together
// (LIGGGHTS: the spring's alone, its dashpot added only while sticking).
const double gt_tested = liggghts ? 0.0 : c.gt;
double ftx = mk * sx - gt_tested * vtx, fty = mk * sy - gt_tested * vty, ftz = mk * sz - gt_tested * vtz;
const double ft_limit = friction * std::fabs(fn);
const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
// Sliding: keep the direction, cap the length, and reset the spring so that
// it agrees with the capped force (the slider of Eq. 4).
const bool sliding = ft2 > ft_limit * ft_limit;
const double cap = ft_limit / std::sqrt(ft2);
const double cx = cap * ftx, cy = cap * fty, cz = cap * ftz;
const double back = -1.0 / c.kt;
const double gt_after = liggghts ? c.gt : 0.0;
ftx = sliding ? cx : (liggghts ? ftx - gt_after * vtx : ftx);
fty = sliding ? cy : (liggghts ? fty - gt_after * vty : fty);
ftz = sliding ? cz : (liggghts ? ftz - gt_after * vtz : ftz);
sx = sliding ? back * (cx + gt_tested * vtx) : sx;
sy = sliding ? back * (cy + gt_tested * vty) : sy;
sz = sliding ? back * (cz + gt_tested * vtz) : sz;
