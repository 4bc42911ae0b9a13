// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Accuracy of the renderer on a mesh against every-cell brute force: render() (walk, and the
// cell-by-cell recast where the walk cannot be trusted) against bruteForceSegments composited in
// sortDepthOrder, exact integrator, one view. Slow (every cell per pixel): keep the image small.
//
//   build/bench/recast_vs_bruteforce ../shared/datasets/unstructured/can.vtu 200 30,20
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "renderer/mesh/mesh_io.h"
#include "renderer/recast.h"
#include "renderer/render.h"
#include "renderer/traversal.h"

using namespace pvr;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: recast_vs_bruteforce MESH [SIZE] [AZ,EL]\n");
    return 2;
  }
  const TetMesh mesh = readMesh({argv[1], "", ""});
  const int size = argc > 2 ? std::atoi(argv[2]) : 200;
  double az = 0.0, el = 0.0;
  if (argc > 3) std::sscanf(argv[3], "%lf,%lf", &az, &el);
  const Camera camera = Camera::fitted(mesh.bounds(), size, size, ViewAngles{az, el, 1.0});
  const TransferFunction tf = TransferFunction::preset("default");
  RenderOptions options;
  options.integrator = IntegratorSpec::parse("exact");
  const RenderResult r = render(mesh, camera, tf, options, PixelSet::fullFrame(size, size));
  const ScalarTransfer transfer(tf, mesh.valueRange());
  const Integrator integrator(transfer, options.integrator, 1.0);
  double squares = 0.0, worst = 0.0;
  long off = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      std::vector<Segment> segments = bruteForceSegments(mesh, camera.ray(x, y));
      sortDepthOrder(segments);
      RayColor c;
      for (const Segment& s : segments) integrator.add(s, c);
      const float* p = r.image.pixel(x, y);
      const double d[4] = {p[0] - c.r, p[1] - c.g, p[2] - c.b, p[3] - c.a};
      double pixel_worst = 0.0;
      for (double v : d) {
        squares += v * v;
        pixel_worst = std::max(pixel_worst, std::fabs(v));
      }
      worst = std::max(worst, pixel_worst);
      off += pixel_worst > 1e-3;
    }
  std::printf("%s %dx%d view %g,%g: %lld rays, %lld walks lost, %lld recast; against brute force RMSE %.3g, max %.3g, "
              "pixels off by more than 1e-3: %ld\n",
              argv[1], size, size, az, el, static_cast<long long>(r.stats.rays), static_cast<long long>(r.stats.lost_rays),
              static_cast<long long>(r.stats.recast_rays), std::sqrt(squares / (4.0 * size * size)), worst, off);
}
