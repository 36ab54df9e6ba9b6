#pragma once
// The volume of a sphere inside a vertical cylinder slab (radius R about (cx, cy), z0 <= z <= z1):
// what a bed's core porosity sums (bed_figures.hpp, bed_core_porosity). Exact for a sphere wholly
// inside or outside, and a spherical cap's formula for one cut by the slab's faces alone; a sphere
// the cylinder cuts is integrated over z, each slice the lens of two circles, by Gauss-Legendre on
// the panels between the heights where the slice's circle touches the cylinder (the integrand's
// kinks), to about 1e-6 of the sphere's volume.
namespace coflux::dem {

struct CylinderSlab {
  double cx = 0, cy = 0, radius = 0, z0 = 0, z1 = 0;
  double volume() const;
};

double sphere_volume_inside(const CylinderSlab& core, double x, double y, double z, double radius);

}  // namespace coflux::dem
