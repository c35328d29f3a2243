evolution:
  mutation_unit: genotype
