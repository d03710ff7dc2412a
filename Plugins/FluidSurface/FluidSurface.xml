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
      <IntVectorProperty name="SmoothingLengthSource"
                         label="Smoothing Length Source"
                         command="SetSmoothingLengthSource"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Estimate"/>
          <Entry value="1" text="Constant"/>
          <Entry value="2" text="Array"/>
        </EnumerationDomain>
        <Documentation>Where h comes from: Estimate computes it from the particle spacing (median nearest distance, refined by the density of full neighbourhoods), Constant uses Smoothing Length for all particles, Array reads Smoothing Length Array.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="SmoothingLengthArray"
                            label="Smoothing Length Array"
                            command="SetInputArrayToProcess"
                            number_of_elements="5"
                            element_types="0 0 0 0 2"
                            default_values="0"
                            panel_visibility="default">
        <ArrayListDomain name="array_list"
                         input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="SmoothingLengthSource" value="2"/>
        </Hints>
        <Documentation>Per-particle smoothing length h. "Estimate" computes h from the particle spacing.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="BoundaryKindSource"
                         label="Boundary Kind Source"
                         command="SetBoundaryKindSource"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Classify"/>
          <Entry value="1" text="Array"/>
        </EnumerationDomain>
        <Documentation>Where the boundary kind comes from: Classify derives it from neighbour counts, Array reads Boundary Kind Array (e.g. the kinds a simulation such as MESHFREE provides).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="BoundaryKindArray"
                            label="Boundary Kind Array"
                            command="SetInputArrayToProcess"
                            number_of_elements="5"
                            element_types="0 0 0 0 2"
                            default_values="1">
        <ArrayListDomain name="array_list"
                         input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="BoundaryKindSource" value="1"/>
        </Hints>
        <Documentation>The point array holding the boundary kind (0 inner, 1 boundary, 2 isolated, 3 wall) given by the simulation, used when Boundary Kind Source is Array.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="SmoothingLength"
                            label="Smoothing Length"
                            command="SetSmoothingLength"
                            number_of_elements="1"
                            default_values="0.1">
        <DoubleRangeDomain name="range" min="0"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="SmoothingLengthSource" value="1"/>
        </Hints>
        <Documentation>h of every particle when Smoothing Length Source is Constant: for data without a dense fluid part to measure the spacing in (only droplets, say).</Documentation>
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
