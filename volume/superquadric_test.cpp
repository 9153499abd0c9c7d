// Seed 001's superquadric probe (eq. 6–7): the pq-norm in scaled form, the probe frame, the
// chord of a line and the screen footprint.
#include "volume/superquadric.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace dc::volume {
namespace {

// p = q = 2 is the Euclidean norm, p = q = 1 the sum and large p, q approach the maximum.
TEST(Superquadric, PqNormMatchesTheClassicalNorms) {
  const glm::vec3 x(0.3f, -0.4f, 1.2f);
  EXPECT_NEAR(pqNorm(x, 2, 2), glm::length(x), 1e-6);
  EXPECT_NEAR(pqNorm(x, 1, 1), 0.3f + 0.4f + 1.2f, 1e-6);
  EXPECT_NEAR(pqNorm(x, 4, 4),
              std::pow(std::pow(0.3, 4) + std::pow(0.4, 4) + std::pow(1.2, 4), 0.25), 1e-5);
  // ‖(‖(x, y)‖2, z)‖4: a cylinder with rounded ends.
  EXPECT_NEAR(pqNorm(x, 2, 4), std::pow(std::pow(0.5, 4) + std::pow(1.2, 4), 0.25), 1e-5);
  EXPECT_NEAR(pqNorm(x, 500, 500), 1.2f, 2e-3);
}

// The scaled form neither overflows nor underflows: p = q = 64 and p = 1, q = 200, at the
// origin, near it and far outside, stay finite, exact at the origin and scale linearly.
TEST(Superquadric, ExtremeExponentsStayFinite) {
  for (const auto& [p, q] : {std::pair{64.0f, 64.0f}, std::pair{1.0f, 200.0f}}) {
    EXPECT_EQ(pqNorm(glm::vec3(0.0f), p, q), 0.0f);
    for (const float s : {1e-30f, 1e-3f, 1.0f, 1e3f, 1e30f}) {
      const glm::vec3 x = s * glm::vec3(0.7f, -0.2f, 0.5f);
      const float n = pqNorm(x, p, q);
      ASSERT_TRUE(std::isfinite(n)) << "p " << p << " q " << q << " scale " << s;
      EXPECT_NEAR(n / s, pqNorm(glm::vec3(0.7f, -0.2f, 0.5f), p, q), 1e-5) << s;
      EXPECT_GE(n, 0.7f * s * (1 - 1e-6f));  // never below the largest coordinate
    }
  }
  // A naive (|x|^64 + ...)^(1/64) overflows at x = 1e3 and underflows at 1e-3.
  EXPECT_NEAR(pqNorm({1e3f, 0.0f, 0.0f}, 64, 64), 1e3f, 1e-2);
  EXPECT_NEAR(pqNorm({1e-3f, 1e-3f, 0.0f}, 64, 64), 1e-3f * std::pow(2.0f, 1.0f / 64), 1e-8);
}

// The probe's frame: translated, rotated and scaled; the unit probe maps to ‖·‖pq = 1.
TEST(Superquadric, FrameTranslatesRotatesAndScales) {
  // 90° about z: the probe's x axis (half-axis 2) lies along the world's y.
  const glm::dmat3 rz90(0, 1, 0, -1, 0, 0, 0, 0, 1);
  const Superquadric sq({10, 20, 30}, rz90, {2, 1, 0.5}, 2, 2);
  EXPECT_NEAR(sq.distance({10, 20, 30}), 0.0f, 1e-6);
  EXPECT_NEAR(sq.distance({10, 22, 30}), 1.0f, 1e-6);  // probe x = 1
  EXPECT_NEAR(sq.distance({11, 20, 30}), 1.0f, 1e-6);  // probe y = −1
  EXPECT_NEAR(sq.distance({10, 20, 30.5}), 1.0f, 1e-6);
  EXPECT_GT(sq.distance({12, 20, 30}), 1.5f);
  for (const glm::dvec3& c : sq.boxCornersWorld()) {
    EXPECT_NEAR(std::abs(c.x - 10), 1.0, 1e-9);
    EXPECT_NEAR(std::abs(c.y - 20), 2.0, 1e-9);
  }
}

// The chord of a line is where the norm is at most 1: exact for a sphere, nothing for a miss,
// and the minimum is the line's closest pq-distance.
TEST(Superquadric, ChordOfALine) {
  const Superquadric sphere({0, 0, 0}, glm::dmat3(1.0), {2, 2, 2}, 2, 2);
  const glm::vec3 o = sphere.probeFromWorld({-10, 1, 0}), d = sphere.probeFromWorldDir({1, 0, 0});
  const auto c = sphere.chord(o, d);
  ASSERT_TRUE(c);
  const float half = std::sqrt(4.0f - 1.0f);
  EXPECT_NEAR(c->tIn, 10.0f - half, 1e-4);
  EXPECT_NEAR(c->tOut, 10.0f + half, 1e-4);
  EXPECT_NEAR(c->tMin, 10.0f, 1e-3);
  EXPECT_NEAR(c->mMin, 0.5f, 1e-5);
  EXPECT_FALSE(sphere.chord(sphere.probeFromWorld({-10, 2.1f, 0}), d));
  // A rounded cube (p = q = 64) along a diagonal-free line through its face: nearly the box.
  const Superquadric cube({0, 0, 0}, glm::dmat3(1.0), {1, 1, 1}, 64, 64);
  const auto cc = cube.chord(cube.probeFromWorld({-5, 0.5f, 0.5f}), {1, 0, 0});
  ASSERT_TRUE(cc);
  EXPECT_NEAR(cc->tIn, 4.0f, 0.02f);
  EXPECT_NEAR(cc->tOut, 6.0f, 0.02f);
  // p = 1, q = 200: an octahedral slab; the line x = y = 0 crosses it over |z| ≤ 1.
  const Superquadric slab({0, 0, 0}, glm::dmat3(1.0), {1, 1, 1}, 1, 200);
  const auto cs = slab.chord(slab.probeFromWorld({0, 0, -3}), {0, 0, 1});
  ASSERT_TRUE(cs);
  EXPECT_NEAR(cs->tIn, 2.0f, 1e-3);
  EXPECT_NEAR(cs->tOut, 4.0f, 1e-3);
}

// The ellipsoid's chord in closed form (p = q = 2) agrees with the search that every other
// shape takes (here p = q = 2.0002, the same shape to 1e-4), on lines through the centre,
// grazing ones, misses and lines from far away, and a tangent line stays finite.
TEST(Superquadric, EllipsoidChordInClosedFormMatchesTheSearch) {
  const glm::dmat3 turn =
      glm::dmat3(glm::vec3(0.36, 0.48, -0.8), glm::vec3(-0.8, 0.6, 0), glm::vec3(0.48, 0.64, 0.6));
  const Superquadric closed({1, 2, 3}, turn, {2, 1, 0.5}, 2, 2);
  const Superquadric search({1, 2, 3}, turn, {2, 1, 0.5}, 2.0002, 2.0002);
  int hits = 0, misses = 0;
  for (int i = 0; i < 200; ++i) {
    const double a = 0.7 * i, b = 1.3 * i;
    const double far = i % 4 == 0 ? 1e4 : 20.0;
    const glm::dvec3 dir(std::cos(a) * std::sin(b), std::sin(a) * std::sin(b), std::cos(b));
    const glm::dvec3 offset = 0.02 * (i % 60) * glm::dvec3(std::sin(b), -std::cos(a), 0.3);
    const glm::vec3 origin = glm::vec3(glm::dvec3(1, 2, 3) - far * dir + offset);
    const glm::vec3 o = closed.probeFromWorld(origin), d = closed.probeFromWorldDir(dir);
    const auto c = closed.chord(o, d);
    const auto s2 = search.chord(search.probeFromWorld(origin), search.probeFromWorldDir(dir));
    if (!c || !s2) {
      // Only a grazing line may meet one shape and not the other.
      if (c || s2) {
        EXPECT_GT((c ? c->mMin : s2->mMin), 0.999f) << i;
      }
      ++misses;
      continue;
    }
    ++hits;
    // Float positions 10^4 away from the probe carry about 10^-3 of its half-axes.
    const float tol = 2e-3f * (static_cast<float>(far) + 1.0f) * 1e-2f + 2e-3f;
    const float normTol = 1e-3f + 4e-7f * static_cast<float>(far);
    EXPECT_NEAR(c->mMin, s2->mMin, normTol) << i;
    if (c->mMin < 0.99f) {
      EXPECT_NEAR(c->tIn, s2->tIn, tol) << i;
      EXPECT_NEAR(c->tOut, s2->tOut, tol) << i;
    }
    EXPECT_LE(c->tIn, c->tMin) << i;
    EXPECT_LE(c->tMin, c->tOut) << i;
    // The crossings lie on the rim.
    EXPECT_NEAR(closed.norm(o + c->tIn * d), 1.0f, normTol) << i;
    EXPECT_NEAR(closed.norm(o + c->tOut * d), 1.0f, normTol) << i;
  }
  EXPECT_GT(hits, 40);
  EXPECT_GT(misses, 10);
  // Tangent to the unit sphere of the probe frame: a chord of one point.
  const Superquadric unit({0, 0, 0}, glm::dmat3(1.0), {1, 1, 1}, 2, 2);
  const auto t = unit.chord({-5, 1, 0}, {1, 0, 0});
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->tIn, 5.0f, 1e-3f);
  EXPECT_NEAR(t->tOut, 5.0f, 1e-3f);
  EXPECT_NEAR(t->mMin, 1.0f, 1e-6f);
}

// The footprint holds the probe's projection, is empty for a probe beside the view and the
// whole image when the probe reaches behind the near plane (the eye inside it).
TEST(Superquadric, ScreenFootprint) {
  const Camera cam = Camera::lookAt({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 40.0, 200, 100, 0.5, 50);
  const Superquadric sq({0, 0, 0}, glm::dmat3(1.0), {1, 1, 1}, 2, 2);
  const glm::ivec4 f = sq.screenFootprint(cam);
  const glm::dvec3 c = cam.pixelFromWorld({0, 0, 0});
  EXPECT_LT(f.x, c.x);
  EXPECT_GT(f.z, c.x);
  EXPECT_LT(f.y, c.y);
  EXPECT_GT(f.w, c.y);
  EXPECT_GT(f.x, 0);
  EXPECT_LT(f.z, 200);
  for (double a = 0; a < 6.3; a += 0.1) {  // the sphere's rim projects inside
    const glm::dvec3 px = cam.pixelFromWorld({std::cos(a), std::sin(a), 0});
    EXPECT_GE(px.x, f.x);
    EXPECT_LT(px.x, f.z);
    EXPECT_GE(px.y, f.y);
    EXPECT_LT(px.y, f.w);
  }
  const Superquadric beside({100, 0, 0}, glm::dmat3(1.0), {1, 1, 1}, 2, 2);
  EXPECT_EQ(beside.screenFootprint(cam).z - beside.screenFootprint(cam).x, 0);
  const Superquadric around({0, 0, 10}, glm::dmat3(1.0), {1, 1, 1}, 2, 2);
  EXPECT_EQ(around.screenFootprint(cam), glm::ivec4(0, 0, 200, 100));
}

}  // namespace
}  // namespace dc::volume
