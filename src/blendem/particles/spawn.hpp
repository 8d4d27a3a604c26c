#pragma once
// Adding particles of a material to the store, with their mass and inertia.
#include <span>

#include "blendem/particles/material.hpp"
#include "blendem/particles/particle_store.hpp"

namespace blendem {

// Appends one particle of material `type` (its diameter, its density) at rest,
// with the next free id. Returns its index.
std::size_t add_particle(ParticleStore& store, const MaterialTable& materials, unsigned type, Vec3 position,
                         Vec3 velocity = {}, Vec3 angular_velocity = {});

void add_particles(ParticleStore& store, const MaterialTable& materials, unsigned type,
                   std::span<const Vec3> positions);
// The same with a diameter for each bead (its mass and inertia from the
// material's density); an empty `diameters` gives the material's own.
void add_particles(ParticleStore& store, const MaterialTable& materials, unsigned type,
                   std::span<const Vec3> positions, std::span<const double> diameters);

}  // namespace blendem
