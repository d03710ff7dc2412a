<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="ParticleNeighborhoods"
                 class="vtkParticleNeighborhoods"
                 label="Particle Neighborhoods">
      <Documentation
        short_help="Smoothing length, neighbour counts and boundary kind of particles."
        long_help="Estimates what a particle fluid needs for surface reconstruction: the smoothing length h of each particle, its number of neighbours within h and its boundary kind (inner, boundary, isolated).">
        First step of the RaySuite FluidSurface preprocessing (thesis section 3.4.2),
        for any point set of particles (SPH or FPM). It adds the point arrays
        SmoothingLength, NeighborCount and BoundaryKind (0 inner, 1 boundary,
        2 isolated, 3 wall). When no smoothing length array is selected, h is
        estimated from the median distance between nearest neighbours divided
        by the Spacing Factor (ideal FPM spacing is about 0.4 h). When no
        boundary kind array is selected, particles with fewer than Isolated
        Neighbor Threshold neighbours are isolated, and particles with fewer
        than Boundary Neighbor Ratio times the typical full neighbourhood are
        boundary particles. Works on data distributed over MPI ranks with the
        same result as on one rank.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point"
                          number_of_components="1" optional="1"/>
        <Documentation>Particles: any point set (polydata, unstructured grid, ...).</Documentation>
      </InputProperty>
      <StringVectorProperty name="SmoothingLengthArray"
                            label="Smoothing Length Array"
                            command="SetInputArrayToProcess"
                            number_of_elements="5"
                            element_types="0 0 0 0 2"
                            default_values="0 0 0 0 Estimate"
                            panel_visibility="default">
        <ArrayListDomain name="array_list" attribute_type="Scalars"
                         input_domain_name="input_array" none_string="Estimate">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Per-particle smoothing length h. "Estimate" computes h from the particle spacing.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="BoundaryKindArray"
                            label="Boundary Kind Array"
                            command="SetInputArrayToProcess"
                            number_of_elements="5"
                            element_types="0 0 0 0 2"
                            default_values="1 0 0 0 Classify"
                            panel_visibility="advanced">
        <ArrayListDomain name="array_list" attribute_type="Scalars"
                         input_domain_name="input_array" none_string="Classify">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Per-particle boundary kind (0 inner, 1 boundary, 2 isolated, 3 wall) given by the simulation. "Classify" derives it from neighbour counts.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="SmoothingLength"
                            label="Smoothing Length"
                            command="SetSmoothingLength"
                            number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>One smoothing length for all particles, used when no smoothing length array is selected. 0 estimates h from the particle spacing; set it for data without a dense fluid part to measure the spacing in (only droplets, say).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpacingFactor"
                            label="Spacing Factor"
                            command="SetSpacingFactor"
                            number_of_elements="1"
                            default_values="0.4">
        <DoubleRangeDomain name="range" min="0.05" max="2.0"/>
        <Documentation>Ideal particle spacing as a fraction of h, used when h is estimated: h = median nearest-neighbour distance / factor. The thesis uses 0.4.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="IsolatedNeighborThreshold"
                         label="Isolated Neighbor Threshold"
                         command="SetIsolatedNeighborThreshold"
                         number_of_elements="1"
                         default_values="20">
        <IntRangeDomain name="range" min="0" max="200"/>
        <Documentation>Particles with fewer neighbours within h are isolated (thesis: 20).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="BoundaryNeighborRatio"
                            label="Boundary Neighbor Ratio"
                            command="SetBoundaryNeighborRatio"
                            number_of_elements="1"
                            default_values="0.7">
        <DoubleRangeDomain name="range" min="0.0" max="1.0"/>
        <Documentation>Non-isolated particles with fewer neighbours than this fraction of the full-neighbourhood count (upper quartile of the counts of non-isolated particles) are boundary particles. A particle on a flat free surface sees about half a full neighbourhood.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="RaySuite"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
