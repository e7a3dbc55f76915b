// e of a built-in preset at an impact speed, through the installed library:
//   restitution PRESET V0   ->   "stainless-steel-smooth v0 = 0.205 m/s: e = 0.39200720431743757 (rebound), St
//   = 3.07..."
#include <cstdlib>
#include <iostream>
#include <string>

#include <pendular/pendular.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: restitution PRESET V0\n";
    return 2;
  }
  try {
    const pendular::api::Case c = pendular::api::Case::preset(argv[1]);
    const double v0 = std::stod(argv[2]);
    const pendular::api::Collision r = pendular::api::collide(c, pendular::api::Impact::speed(v0));
    std::cout.precision(17);  // every digit of the double: the same as `pendular collide --json`
    std::cout << c.name() << " v0 = " << argv[2] << " m/s: e = " << r.e << " (" << r.outcome << "), St = " << r.St
              << '\n';
  } catch (const pendular::InputError& e) {
    std::cerr << "bad input: " << e.what() << '\n';
    return 2;
  } catch (const pendular::NumericalError& e) {
    std::cerr << "numerical failure: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
