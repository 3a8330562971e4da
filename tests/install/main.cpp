// Built by scripts/test.sh against an installed Puppetry: proves find_package(puppetry) works.
#include <motion/bvh.h>
#include <motion/sample.h>

#include <cstdio>

int main() {
  const puppetry::motion::Motion m = puppetry::motion::sample_walk();
  const puppetry::motion::Motion back = puppetry::motion::parse_bvh(puppetry::motion::format_bvh(m));
  std::printf("installed puppetry::motion: %d frames round-tripped\n", back.frame_count());
  return back.frame_count() == m.frame_count() ? 0 : 1;
}
