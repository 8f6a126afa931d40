// Smoke test of a collo consumer: forward-mode AD through collo::Jet and, when linked to
// collo::ipopt (which defines COLLO_HAS_IPOPT), an Ipopt application.
#include <collo/ad/jet.hpp>

#include <cstdio>

#ifdef COLLO_HAS_IPOPT
#include <IpIpoptApplication.hpp>
#endif

int main() {
  using Jet = collo::Jet<double, 2>;
  const Jet x(3.0, 0);  // seeds d/dx
  const Jet y(4.0, 1);  // seeds d/dy
  const Jet f = x * y;
  if (f.a != 12.0 || f.v[0] != 4.0 || f.v[1] != 3.0) {
    std::printf("collo::Jet: x*y at (3,4) = %g, grad (%g, %g); expected 12, (4, 3)\n", f.a,
                static_cast<double>(f.v[0]), static_cast<double>(f.v[1]));
    return 1;
  }

#ifdef COLLO_HAS_IPOPT
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    std::printf("Ipopt: Initialize() failed\n");
    return 2;
  }
  std::printf("collo consumer OK (with Ipopt)\n");
#else
  std::printf("collo consumer OK (without Ipopt)\n");
#endif
  return 0;
}
