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
    <SourceProxy name="AnisotropicKernels"
                 class="vtkAnisotropicKernels"
                 label="Anisotropic Kernels"
>
      <Documentation
        short_help="Anisotropic kernels of a particle fluid for direct ray tracing of its surface."
        long_help="The FluidSurface preprocessing of thesis section 3.4.2: thick boundary, connected components, Laplacian smoothing, automatic kernel scaling, weighted PCA, velocity stretching of isolated particles, ellipsoid bounds and densities.">
        Builds the anisotropic kernel representation of a particle fluid
        (Yu and Turk's surface definition as adapted in the thesis): per
        particle a role (0 inner sphere, 1 kernel, 2 skipped), the kernel
        matrix G (KernelMatrix, 9 components), the coefficient det(G)/rho,
        the density rho, the smoothed position, the ellipsoid's bounds
        (KernelExtent) and its semi-axes and rotation (PrincipalStretch,
        PrincipalRotation as quaternion w x y z, as newer ParaView Point
        Gaussian and OpenVDB use). h and boundary kinds are estimated or
        taken from arrays as in Particle Neighborhoods. Particles with
        NaN/Inf positions, h or velocity are skipped (role 2) with one warning.
        On data distributed over MPI ranks each step is split over the ranks
        (thesis 3.5; PreprocessedByRank shows which rank computed a kernel),
        with the same result as on one rank; PreprocessingSeconds (field
        data) gives the time of each step.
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
        <InputArrayDomain name="input_vectors" attribute_type="point"
                          number_of_components="3" optional="1"/>
        <Documentation>Particles: any point set.</Documentation>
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
      <IntVectorProperty name="UseVelocity" label="Use Velocity" command="SetUseVelocity"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Stretch isolated particles along their velocity (Velocity Array).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="VelocityArray" label="Velocity Array"
                            command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2"
                            default_values="2">
        <ArrayListDomain name="array_list" input_domain_name="input_vectors">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="UseVelocity" value="1"/>
        </Hints>
        <Documentation>Point array with the particle velocities (3 components).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="ThickBoundaryRadius" label="Thick Boundary Radius" command="SetThickBoundaryRadius"
                            number_of_elements="1" default_values="0.8" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>r_b: particles within r_b h of a boundary particle form the thick boundary and become kernels; the rest are inner spheres.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ComponentRadius" label="Component Radius" command="SetComponentRadius"
                            number_of_elements="1" default_values="0.45" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>r_cc: thick-boundary particles closer than r_cc h are connected (connected components keep approaching fluid parts from attracting each other).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SmoothingRadius" label="Smoothing Radius" command="SetSmoothingRadius"
                            number_of_elements="1" default_values="1.25" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>r_s = r_b + r_cc: the neighbourhood of the Laplacian smoothing pass, in h.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Lambda" label="Smoothing Lambda" command="SetLambda"
                            number_of_elements="1" default_values="0.9" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Strength of the one Laplacian smoothing pass of the thick boundary.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LambdaFewNeighbors" label="Smoothing Lambda (Few Neighbors)" command="SetLambdaFewNeighbors"
                            number_of_elements="1" default_values="0.1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Smoothing strength for particles with fewer than Isolated Neighbor Threshold neighbours (keeps droplet clusters from collapsing).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AnisotropyRatio" label="Anisotropy Ratio" command="SetAnisotropyRatio"
                            number_of_elements="1" default_values="4" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="100"/>
        <Documentation>k_r: largest ratio between the longest and shortest ellipsoid axis.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaxNormalizedVelocity" label="Max Normalized Velocity" command="SetMaxNormalizedVelocity"
                            number_of_elements="1" default_values="50" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.000001" max="1000000"/>
        <Documentation>v_max: normalized speed |v|/h at which isolated particles are stretched most.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaxDeformation" label="Max Deformation" command="SetMaxDeformation"
                            number_of_elements="1" default_values="0.3" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>d: isolated particles stretch by up to 1 + d along their velocity.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="IsolatedSize" label="Isolated Size" command="SetIsolatedSize"
                            number_of_elements="1" default_values="0.35" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.001" max="10"/>
        <Documentation>k_n: size of isolated particles' kernels in h (keeps droplets from looking bold).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="InnerSphereScale" label="Inner Sphere Scale" command="SetInnerSphereScale"
                            number_of_elements="1" default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>s: radius of inner spheres in h (large enough to overlap without holes, small for fast traversal).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ScalingSamples" label="Scaling Samples" command="SetScalingSamples"
                         number_of_elements="1" default_values="2000" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="1000000"/>
        <Documentation>Inner particles sampled for the automatic kernel scaling k_s(h).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ScalingBuckets" label="Scaling Buckets" command="SetScalingBuckets"
                         number_of_elements="1" default_values="20" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="1000"/>
        <Documentation>Buckets of h the k_s samples are averaged into before the fit.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ScalingDegree" label="Scaling Degree" command="SetScalingDegree"
                         number_of_elements="1" default_values="4" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="8"/>
        <Documentation>Degree of the least-squares polynomial k_s(h) (lower when h takes fewer values).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="RaySuite"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
