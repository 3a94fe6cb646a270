// Fragment analysis of a damaged rock state: fragments (connected intact rock), crushed-zone
// radius and radial cracks around blast holes. Post-processing only; reads Particles<D>.
//
// Definitions (a median is the middle value, or the mean of the two middle ones for an even
// count; hbar = median smoothing length h of the rock particles, Delta_b = (m_b/rho_b)^(1/D)
// the volume-equivalent spacing of particle b, "rock" = a particle whose material is listed in
// solidMaterials; distances from a hole are Euclidean in D dimensions from the hole centre's
// first D coordinates, except for a cylindrical 3D hole, below):
//
// Fragments. A rock particle is intact if damage < damageThreshold. Two intact particles a, b are
//   bonded if they are kernel neighbours (r_ab < 2 h_ab, NeighborGrid) and the bond is not cut:
//   a bond is cut by any other, non-intact particle c (damaged rock or another material) that
//   projects strictly inside the segment ab at a distance < bondBlockRadius * Delta_c from it.
//   (Without the cut rule a crack one particle wide would not separate anything when h > Delta:
//   the particles on either side are kernel neighbours. bondBlockRadius = 0 turns it off.)
//   Fragments are the connected components of the bond graph (union-find); every intact particle
//   is in exactly one (isolated intact particles are one-particle fragments). Fragment ids are
//   0, 1, ... in the order of the smallest particle id (Particles::id) they contain, and every sum
//   is taken in particle-id order, so the report does not depend on storage order or threads.
//   Per fragment: size = sum m/rho (length in 1D, area per unit thickness in 2D, volume in 3D);
//   equivalent diameter = length (1D), sqrt(4A/pi) (2D), cbrt(6V/pi) (3D); centroid = centre of
//   mass; velocity = mass-weighted mean.
//
// Cylindrical holes (3D, BlastHole::axis not zero: a long charge, sim/Charges.hpp). The
//   distance of a rock particle from the hole is its distance from the axis, and only rock beside
//   the charged length is measured: a particle with |s| <= halfLength - Delta_h (s its position
//   along the axis from the centre, halfLength the hole's, Delta_h the larger of the hole's
//   spacing and the rock's largest lattice spacing as set up, Particles::spacing; a spacing in
//   from each end, as on a shared lattice the rock beyond an end lies half a spacing or more
//   beyond the last charged cell; a rock lattice offset from the charge's can put a layer on
//   that limit, where round-off decides): the hole wall, the crushed zone and the cracks of a
//   long charge are those of its cross-section, not a mixture of its radial and axial extent.
//   Compact 3D holes (axis 0) are measured spherically.
//
// Several holes. Each hole is measured over the rock nearer to it than to any other hole (the
//   distance from a compact hole's centre, from a cylindrical hole's axis segment, centre +-
//   halfLength along the axis; ties go to the first hole), so that a neighbour's crushed zone
//   and cracks are not counted as this hole's. Crack samples in another hole's rock find no
//   rock of this hole: "outside" below. With one hole every rock particle is its.
//
// Hole wall. r_w = holeRadii[k] if given, else the distance of the nearest rock particle minus
//   half its Delta (clamped at 0).
//
// Crushed-zone radius R_c. f(r) = (volume of crushed rock, damage > crushedThreshold) / (volume of
//   all rock) over the annulus |d - r| < hbar (width 2 hbar; rock exists only beyond r_w, so near
//   the wall the annulus is one-sided). f is sampled at r = r_w + i hbar/4, i = 0, 1, ...;
//   R_c is where f first drops below 0.5, linearly interpolated between the last sample with
//   f >= 0.5 and the first with f < 0.5 (empty annuli are skipped). R_c = r_w if already
//   f(r_w) < 0.5 (no crushed zone, or one thinner than about hbar/2), and the largest rock distance
//   if f never drops below 0.5 (crushedToEdge: the crushed rock reaches the farthest rock, so
//   R_c is a lower bound set by the block). For a sharp disc of crushed rock of radius
//   R0 >= r_w + 2 hbar this gives R_c = R0 up to the lattice.
//
// Radial cracks (2D, and cylindrical 3D holes in the plane through the centre normal to the axis;
//   1D and compact 3D holes have none: cracksTraced false). In 3D the measured rock particles
//   within 0.75 Delta_h of that plane (the layer on it, or the two either side) are projected onto
//   it, in right-handed in-plane axes (u, w, axis): for an axis pointing up (BlastHole: z > 0), u =
//   the unit projection of the x axis onto the plane (of the y axis if the hole's axis has |x
//   component| > 0.9) and w = axis x u; for a horizontal axis w = z (up) and u = w x axis. The
//   picture is seen from the axis's end, looking down it. Angles are measured in (u, w): for an
//   axis along z they are the usual atan2(y, x), for a hole leaning in any direction u stays near x
//   and w near y, and for a horizontal hole along y u = -x, w = z. Circles r_j = r_s + j hbar/2,
//   r_s = R_c + hbar, out to the farthest rock particle. Each circle is sampled at M = max(64,
//   ceil(2 pi r/(hbar/4))) equally spaced angles; a sample takes the damage of the nearest rock
//   particle within hbar; without one it is "void" if no solid particle at all (of the materials
//   findFragments is given as solids) is within hbar (in 3D none of the plane's layer) and the point
//   is connected through such points to the edge of a square round the circles (on a raster of
//   hbar/4, the point's cell or one of the eight round it: an exterior void, beyond a free face
//   or in an open joint through the block), else
//   "outside" (another hole's rock or another solid, or a void enclosed by the rock, such as an
//   opened crack). Fluid particles (the products, vented or still in the hole) fill a void and do
//   not close it: a face the products have vented onto is still a face (until 2026-12-21 they hid
//   it), and products in an enclosed opening leave it enclosed. But the hole's cavity is then
//   exterior too once it has vented to a face through an opening wider than 2 hbar, and a crack
//   opened wider than 4 hbar from it (the products' path) is then read as reaching a face where it
//   opens that wide, and is measured only to there. No case of the repository has met this
//   (docs/design.md "Fragments"). Samples with damage >= damageThreshold are damaged; an outside or
//   void run no longer than 4 hbar between two damaged runs is an open crack and counts as damaged;
//   a circle without any intact sample has no arcs (a damaged ring, not cracks). An arc is a maximal
//   run of damaged samples; a face arc is one next to a void run (damaged rock at a free surface: a
//   free face, an open joint). Arcs on circles j and j+1 or j+2 are linked when their angular
//   intervals, each widened by hbar/r, overlap; a crack is a connected set of linked interior
//   (non-face) arcs (a branched crack is one crack; its tip is its farthest arc). A crack reaches a
//   free face where one of its arcs is linked to a face arc, or overlaps, in the same way, a void
//   run on a circle within two of its own (a crack meeting an undamaged face): faceRadius is the
//   smallest such circle radius. Face arcs link nothing further, so a crack ends at the face it
//   reaches instead of running on along a damaged face band to the block's corners, two cracks
//   reaching one band stay two, and the band itself is no crack. rInner, rOuter = smallest and
//   largest circle radius of its arcs (and of faceRadius); cracks with rOuter - rInner <
//   minCrackLength * hbar are dropped (isolated damaged particles, noise). A crack starting at
//   rInner <= r_s + hbar is a radial crack from the crushed zone: crackCount counts these, and their
//   length is rOuter - r_w (from the hole wall to the tip; cracksToFace counts those that reach a
//   free face). Tips are where the circles last see damage, so a crack that reaches a face ends up
//   to 1.5 hbar beyond the face's outermost particles (hbar, the samples' reach, and the circles'
//   spacing hbar/2). Other cracks (initiated away from the hole, e.g. at free faces or another hole)
//   are listed with fromCrushedZone = false and length rOuter - rInner. Also reported: the number of
//   arcs on every circle, and on the circle nearest the reference radius max(1.5 R_c, r_s) (the
//   plain "count on a circle").
//
// Profile along a cylindrical hole (3D). The crushed zone and cracks vary along a long charge (the
//   primer's end, the stemming, a free face near the collar), so they are also measured in
//   profilePlanes planes normal to the axis at s_i = L (2i + 1)/N - L, i = 0 .. N-1 (L = halfLength
//   - Delta_h, the measured length's half; N odd puts one on the mid-plane), along the axis: from
//   the bottom up (the axis points up), for a horizontal hole from its end at -axis.
//   Each plane is measured like a 2D hole from the hole's rock within 0.75 Delta_h of it: its own
//   wall (the given hole radius, or its nearest rock's distance less half its spacing), crushed
//   radius, and radial cracks beyond its own crushed zone. The hole's own crushed radius and
//   cracks (above) stay those of the whole measured length and of the mid-plane.
//
// Peak particle velocity (PPV; Particles::peakSpeed, the largest |v| a particle has had at the end
//   of a step; a snapshot without `peak_speed` has none and no PPV is reported). Over the hole's
//   measured rock, rings of width 2 hbar from the wall outwards (distances as above): per ring the
//   mean distance, the median and the largest PPV. Beyond the crushed zone (rings with mean
//   distance >= max(R_c, r_w) + hbar) the medians are fitted by least squares in log-log as
//   PPV = K d^-beta, the attenuation law of blast vibration (K the PPV at 1 m; the charge-weight
//   scaling of Holmberg-Persson or Devine is left to the user: one charge has one weight), up to
//   the first ring that is not complete (its rock less than 0.9 of the annulus's volume: a face
//   cuts it; for a cylinder the annulus over the measured length; in 1D, where a ring holds two or
//   three particles a side, a side with less rock than the ring's width less one particle) or
//   whose median is below half the
//   ring before's (no geometric spreading falls so fast over 2 hbar: the wave has not got there
//   yet); fitted when at least three rings are. Reflections from the block's faces are in the data.
//
// Units: those of the particles (SI: m, kg, m/s); angles in rad, atan2 convention (-pi, pi].
#pragma once
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/BlastHole.hpp"
#include "core/Dim.hpp"
#include "io/Json.hpp"
#include "io/Vtu.hpp"
#include "sph/Particles.hpp"

namespace blastsph {

struct FragmentOptions {
    double damageThreshold = 0.9;   ///< rock with damage < this is intact (bonds fragments)
    std::vector<BlastHole> holes;   ///< blast holes (core/BlastHole.hpp): crushed zone and radial cracks
    std::vector<double> holeRadii;  ///< hole wall radii, one per hole; empty: estimated (see above)
    double crushedThreshold = 0.99; ///< rock with damage > this is crushed (fully damaged)
    double bondBlockRadius = 0.75;  ///< a non-intact particle c cuts a bond within this x Delta_c; 0: off
    double minCrackLength = 3.0;    ///< shortest radial extent of a crack, in units of hbar
    int profilePlanes = 5;          ///< planes of a cylindrical hole's profile along its axis (0: none)
    /// Time of the state analysed: a hole with BlastHole::firesAt > time has not fired. +inf (not
    /// given): every hole that is lit at all counts as fired.
    double time = std::numeric_limits<double>::infinity();
};

struct Fragment {
    int id = -1;
    std::int64_t firstParticle = -1;  ///< smallest particle id in the fragment
    long particles = 0;
    double mass = 0;
    double size = 0;      ///< sum m/rho: length (1D), area per unit thickness (2D), volume (3D)
    double diameter = 0;  ///< equivalent diameter: length, sqrt(4A/pi), cbrt(6V/pi)
    Vec3 centroid = Vec3::Zero();  ///< centre of mass (zero beyond D)
    Vec3 velocity = Vec3::Zero();  ///< mass-weighted mean velocity (zero beyond D)
};

struct RadialCrack {
    double angle = 0;     ///< direction of its innermost arc (rad)
    double tipAngle = 0;  ///< direction of its outermost arc (rad)
    double rInner = 0, rOuter = 0;  ///< radial extent (circle radii)
    double length = 0;    ///< rOuter - hole wall if fromCrushedZone, else rOuter - rInner
    bool fromCrushedZone = false;
    bool reachesFace = false;  ///< it reaches a free surface (a void beside the rock)
    double faceRadius = 0;     ///< the circle radius where it first does (0 if it does not)
};

/// One plane of a cylindrical hole's profile along its axis (header "Profile along a cylindrical hole").
struct PlaneProfile {
    double along = 0;          ///< the plane's position along the axis from the hole's centre (up: +)
    long rockParticles = 0;    ///< the hole's rock in its layer (0: the rest of the row is empty)
    double holeRadius = 0, crushedRadius = 0;  ///< the layer's wall (given or estimated) and R_c
    bool crushedToEdge = false;
    int crackCount = 0, cracksToFace = 0;      ///< radial cracks from the layer's crushed zone
    double maxCrackLength = 0;
};

struct HoleReport {
    Vec3 centre = Vec3::Zero();
    Vec3 axis = Vec3::Zero();  ///< unit axis of a cylindrical 3D hole, 0 for a compact one
    double halfLength = 0;     ///< cylindrical: the charge's half-extent along the axis (0 for compact)
    double spacing = 0;        ///< cylindrical: Delta_h, the spacing its end margin and mid-plane use
    double firesAt = 0;        ///< BlastHole::firesAt (+inf: never lit)
    /// Fired by the time analysed (FragmentOptions::time >= firesAt, and firesAt finite). Before it
    /// fires, its crushed zone and cracks are the damage other charges' waves did to its rock.
    bool fired = true;
    long measuredParticles = 0;  ///< rock particles measured (its own, beside a cylinder's length)
    double holeRadius = 0;     ///< r_w (given or estimated)
    double crushedRadius = 0;  ///< R_c
    bool crushedToEdge = false;  ///< crushed rock reaches the farthest rock: R_c is a lower bound
    bool cracksTraced = false;  ///< 2D, or a cylindrical hole with rock in its mid-plane
    int crackCount = 0;        ///< radial cracks from the crushed zone
    int cracksToFace = 0;      ///< of those, the ones that reach a free surface
    double maxCrackLength = 0, meanCrackLength = 0;  ///< over those cracks, 0 if none
    double referenceRadius = 0;  ///< max(1.5 R_c, r_s)
    int arcsAtReference = 0;     ///< damaged arcs on the circle nearest referenceRadius
    std::vector<RadialCrack> cracks;   ///< all cracks kept, ordered by angle
    std::vector<double> circleRadius;  ///< scanned circles r_j
    std::vector<int> circleArcs;       ///< damaged arcs on each circle
    std::vector<PlaneProfile> profile; ///< cylindrical: planes along the axis (s increasing: from the bottom)
    // Peak particle velocity against distance (empty when the particles carry no peak speed)
    std::vector<double> ppvDistance, ppvMedian, ppvMax;  ///< per ring: mean distance, median and largest PPV
    double ppvFitFrom = 0, ppvFitTo = 0;  ///< the fitted rings' distances lie between these
    int ppvRings = 0;          ///< rings fitted
    bool ppvFitted = false;    ///< at least 3 rings with PPV > 0 beyond ppvFitFrom
    double ppvCoefficient = 0, ppvExponent = 0;  ///< PPV = K d^-beta (K in m/s at d = 1 m, beta)
};

struct FragmentReport {
    int dim = 0;
    double damageThreshold = 0;
    std::vector<Fragment> fragments;  ///< ordered by id
    std::vector<int> fragmentOf;      ///< per particle (storage order at the call), -1 if not in one
    long solidParticles = 0, intactParticles = 0;
    double solidMass = 0, intactMass = 0;
    double hbar = 0;  ///< median h of the rock particles
    std::vector<HoleReport> holes;  ///< one per FragmentOptions::holes entry
};

/// Fragments, crushed zones and radial cracks (definitions above). P needs x, v, mass, rho, h,
/// damage, material, id of equal size. Throws std::invalid_argument on inconsistent input.
template <int D>
FragmentReport findFragments(const Particles<D>& P, const std::vector<int>& solidMaterials,
                             const FragmentOptions& opt = {});

/// One row per fragment: id,first_particle_id,particles,mass,size,diameter,x,y,z,vx,vy,vz.
std::string fragmentsCsv(const FragmentReport& report);

/// Summary: counts, masses, largest fragment, and per hole ("holes": {"0": {...}, ...}) wall and
/// crushed radius (and whether it reaches the edge), crack count, lengths and angles; the axis
/// and half-length of a cylindrical hole.
JsonObject fragmentsJson(const FragmentReport& report);

/// Point-data array "fragment" (fragment id per particle, -1 outside fragments) for writeVtu.
VtuField fragmentVtuField(const FragmentReport& report);

/// Writes dir/fragments.csv and dir/fragments.json atomically (dir must exist).
void writeFragmentReport(const std::filesystem::path& dir, const FragmentReport& report);

}  // namespace blastsph
