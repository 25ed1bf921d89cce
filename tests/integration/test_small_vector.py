"""The CVODES vectors' replaced operations (cpp/src/small_vector.cpp) against SUNDIALS's own serial
vector, to the bit: a driver compiled here runs both on random vectors and coefficients (the
special cases of the serial vector included: +-1, 0, a == b, a == -b, results written over an
operand) and counts the operations whose results differ in any bit."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

DRIVER = r"""
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "small_vector.hpp"

namespace {
std::mt19937_64 rng(12345);
double pick() {  // the serial vector's special cases among random values
  static const double special[] = {1.0, -1.0, 0.0, 0.5, -0.5, 2.0};
  std::uniform_int_distribution<int> which(0, 9);
  int k = which(rng);
  if (k < 6) return special[k];
  return std::normal_distribution<double>(0.0, 3.0)(rng);
}
void fill(N_Vector v) {
  for (sunindextype i = 0; i < NV_LENGTH_S(v); ++i) NV_DATA_S(v)[i] = pick() + (i % 3) * 0.1;
}
void copy(N_Vector from, N_Vector to) {
  std::memcpy(NV_DATA_S(to), NV_DATA_S(from), sizeof(double) * NV_LENGTH_S(from));
}
bool same(N_Vector a, N_Vector b) {
  return std::memcmp(NV_DATA_S(a), NV_DATA_S(b), sizeof(double) * NV_LENGTH_S(a)) == 0;
}
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

int main() {
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  long checks = 0, differ = 0;
  auto check = [&](bool ok, const char* what) {
    ++checks;
    if (!ok) { ++differ; std::printf("differs: %s\n", what); }
  };
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = 1 + trial % 11;
    // five operands of each kind: r* serial (the reference), s* small
    std::vector<N_Vector> r(5), s(5);
    for (int j = 0; j < 5; ++j) {
      r[j] = N_VNew_Serial(n, ctx);
      s[j] = shockheat::new_small_vector(n, ctx);
      fill(r[j]);
      copy(r[j], s[j]);
    }
    const double a = pick(), b = trial % 4 == 0 ? a : (trial % 4 == 1 ? -a : pick());
    const int alias = trial % 3;  // z separate, z = x, z = y
    N_Vector rz = alias == 0 ? r[2] : r[alias - 1], sz = alias == 0 ? s[2] : s[alias - 1];
    N_VLinearSum(a, r[0], b, r[1], rz);
    N_VLinearSum(a, s[0], b, s[1], sz);
    check(same(rz, sz), "linear sum");
    for (int j = 0; j < 5; ++j) copy(r[j], s[j]);
    N_VScale(a, r[3], alias == 0 ? r[4] : r[3]);
    N_VScale(a, s[3], alias == 0 ? s[4] : s[3]);
    check(same(r[3], s[3]) && same(r[4], s[4]), "scale");
    N_VProd(r[0], r[1], r[2]); N_VProd(s[0], s[1], s[2]); check(same(r[2], s[2]), "prod");
    N_VDiv(r[0], r[3], r[2]); N_VDiv(s[0], s[3], s[2]); check(same(r[2], s[2]), "div");
    N_VAbs(r[1], r[2]); N_VAbs(s[1], s[2]); check(same(r[2], s[2]), "abs");
    N_VInv(r[2], r[4]); N_VInv(s[2], s[4]); check(same(r[4], s[4]), "inv");
    N_VAddConst(r[0], b, r[2]); N_VAddConst(s[0], b, s[2]); check(same(r[2], s[2]), "add const");
    N_VConst(a, r[2]); N_VConst(a, s[2]); check(same(r[2], s[2]), "const");
    check(same(N_VWrmsNorm(r[0], r[1]), N_VWrmsNorm(s[0], s[1])), "wrms norm");
    check(same(N_VWSqrSumLocal(r[0], r[1]), N_VWSqrSumLocal(s[0], s[1])), "weighted square sum");
    check(same(N_VMaxNorm(r[0]), N_VMaxNorm(s[0])), "max norm");
    check(same(N_VMin(r[1]), N_VMin(s[1])), "min");
    for (int j = 0; j < 5; ++j) copy(r[j], s[j]);
    const int nv = 1 + trial % 4;
    std::vector<double> c(nv);
    for (double& value : c) value = pick();
    N_Vector rx[4] = {r[0], r[1], r[3], r[4]}, sx[4] = {s[0], s[1], s[3], s[4]};
    N_Vector rlc = alias == 1 ? r[0] : r[2], slc = alias == 1 ? s[0] : s[2];
    N_VLinearCombination(nv, c.data(), rx, rlc);
    N_VLinearCombination(nv, c.data(), sx, slc);
    check(same(rlc, slc), "linear combination");
    for (int j = 0; j < 5; ++j) copy(r[j], s[j]);
    N_Vector ry[2] = {r[1], r[3]}, sy[2] = {s[1], s[3]};
    N_Vector rw[2] = {r[2], r[4]}, sw[2] = {s[2], s[4]};
    N_VScaleAddMulti(2, c.data(), r[0], ry, alias == 0 ? rw : ry);
    N_VScaleAddMulti(2, c.data(), s[0], sy, alias == 0 ? sw : sy);
    check(same(r[1], s[1]) && same(r[2], s[2]) && same(r[3], s[3]) && same(r[4], s[4]), "scale-add-multi");
    N_VScaleVectorArray(2, c.data(), ry, alias == 0 ? rw : ry);
    N_VScaleVectorArray(2, c.data(), sy, alias == 0 ? sw : sy);
    check(same(r[1], s[1]) && same(r[2], s[2]) && same(r[3], s[3]) && same(r[4], s[4]), "scale vector array");
    N_Vector clone = N_VClone(s[0]);  // clones keep the replaced operations
    check(clone->ops->nvlinearsum == s[0]->ops->nvlinearsum && clone->ops->nvlinearsum != r[0]->ops->nvlinearsum,
          "clone's operations");
    N_VDestroy(clone);
    for (int j = 0; j < 5; ++j) { N_VDestroy(r[j]); N_VDestroy(s[j]); }
  }
  SUNContext_Free(&ctx);
  std::printf("%ld checks, %ld differ\n", checks, differ);
  return differ == 0 ? 0 : 1;
}
"""


def test_small_vector_operations_are_the_serial_vectors_to_the_bit(tmp_path: Path) -> None:
    compiler = shutil.which("g++") or shutil.which("c++")
    if compiler is None:
        pytest.skip("no C++ compiler to build the driver")
    driver, program = tmp_path / "driver.cpp", tmp_path / "driver"
    driver.write_text(DRIVER)
    # The flags of the extension's Release build (no -march: no fused multiply-add).
    command = [compiler, "-O3", "-std=c++17", f"-I{REPO / 'cpp' / 'include'}", f"-I{REPO / 'cpp' / 'src'}",
               str(driver), str(REPO / "cpp" / "src" / "small_vector.cpp"), "-o", str(program),
               "-lsundials_nvecserial", "-lsundials_generic"]  # fmt: skip
    built = subprocess.run(command, capture_output=True, text=True)
    assert built.returncode == 0, built.stderr[-3000:]
    ran = subprocess.run([str(program)], capture_output=True, text=True, timeout=120)
    assert ran.returncode == 0, ran.stdout[-3000:]
    assert ran.stdout.strip().endswith("checks, 0 differ")
