#include "io/results.hpp"

#include <sstream>

#include "io/files.hpp"

namespace talus::io {

std::string particles_csv(const dem::Particles& p) {
  std::ostringstream os;
  os << "id,parent_id,generation,x,y,angle,area_m2,min_feret_m,n_vertices,vertices\n";
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    os << p.id[i] << ',' << p.parent_id[i] << ',' << p.generation[i] << ',' << format_double(p.position[i].x)
       << ',' << format_double(p.position[i].y) << ',' << format_double(p.angle[i]) << ','
       << format_double(p.area[i]) << ',' << format_double(p.size[i]) << ',' << p.count[i] << ',';
    bool first = true;
    for (Vec2 v : p.world(i)) {
      os << (first ? "" : " ") << format_double(v.x) << ' ' << format_double(v.y);
      first = false;
    }
    os << '\n';
  }
  return os.str();
}

}  // namespace talus::io
