<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="FluidSurfaceRepresentation"
                         class="vtkFluidSurfaceRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="SurfaceRepresentation">
      <Documentation>
        Fluid Surface: the free surface of a particle fluid, ray traced
        directly from anisotropic kernels with Embree (thesis section 3.4.3),
        no mesh. Particles without kernel arrays are preprocessed like the
        Anisotropic Kernels filter does.
      </Documentation>
      <DoubleVectorProperty name="SurfaceThreshold" label="Surface Threshold"
                            command="SetSurfaceThreshold" number_of_elements="1"
                            default_values="0.2">
        <DoubleRangeDomain name="range" min="0.01" max="1"/>
        <Documentation>Iso value of the normalized density field phi (thesis: 0.2).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SamplingStep" label="Sampling Step"
                            command="SetSamplingStep" number_of_elements="1"
                            default_values="0.1">
        <DoubleRangeDomain name="range" min="0.001" max="1"/>
        <Documentation>Distance between field samples along a ray, in average h (thesis: 0.1). Smaller finds thinner features and costs more samples.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="BisectionSteps" label="Bisection Steps"
                         command="SetBisectionSteps" number_of_elements="1"
                         default_values="6">
        <IntRangeDomain name="range" min="0" max="32"/>
        <Documentation>Value-weighted bisection iterations refining each hit.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OffsetCulling" label="Offset Culling"
                         command="SetOffsetCulling" number_of_elements="1"
                         default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>First pass with only the kernels near the frontmost one (thesis 3.4.3); a full traversal follows when it finds no surface.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CullingOffset" label="Culling Offset"
                            command="SetCullingOffset" number_of_elements="1"
                            default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Offset of offset culling, in average h (thesis: 0.5).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TraversalSegment" label="Traversal Segment"
                            command="SetTraversalSegment" number_of_elements="1"
                            default_values="4" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>When the first pass finds no surface, the full traversal gathers the kernels of one segment of this many average h after the other, so a surface a little behind the first kernel does not cost every kernel along the ray (0: the whole ray at once, as the thesis).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ScreenTileSize" label="Screen Tile Size"
                         command="SetScreenTileSize" number_of_elements="1"
                         default_values="8" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="64"/>
        <Documentation>The first pass of the camera rays walks, per tile of this many pixels square, the kernels that project there from front to back instead of traversing Embree's BVH per pixel: the same surface, found faster (0: Embree for every ray).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AmbientOcclusionSamples" label="Ambient Occlusion Samples"
                         command="SetAmbientOcclusionSamples" number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" max="256"/>
        <Documentation>Ambient occlusion rays per surface hit (0: none are cast). They use the cheap occlusion path: inner spheres first, no refinement.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="AmbientOcclusionDistance" label="Ambient Occlusion Distance"
                            command="SetAmbientOcclusionDistance" number_of_elements="1"
                            default_values="2">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>How far ambient occlusion rays reach, in average h.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Shadows" label="Shadows"
                         command="SetShadows" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Hard shadows from the view's directional lights other than the headlight (the light kit's key, fill and back lights). Shadow rays use the cheap occlusion path; none are cast when no such light is on.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="OpacityCutoff" label="Opacity Cutoff"
                            command="SetOpacityCutoff" number_of_elements="1"
                            default_values="0.99" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.5" max="1"/>
        <Documentation>With Opacity below 1, continuation rays go on behind each crossing of the surface until the layers blended so far reach this opacity.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaxLayers" label="Max Layers"
                         command="SetMaxLayers" number_of_elements="1"
                         default_values="16" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="256"/>
        <Documentation>With Opacity below 1, at most this many crossings of the surface (entries and exits) are blended per pixel.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SecondaryRaysOverRanks" label="Secondary Rays Over Ranks"
                         command="SetSecondaryRaysOverRanks" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="All Kernels (exact)"/>
          <Entry value="1" text="Own Box Only (approximate)"/>
          <Entry value="2" text="Own Box + Occluder Grid (approximate)"/>
        </EnumerationDomain>
        <Documentation>On several MPI ranks with Ambient Occlusion or Shadows: All Kernels gives every rank every kernel and each casts its rows (the picture of one rank, memory not divided); Own Box Only renders sort-last, each rank's occlusion and shadow rays seeing only its own and its ghost kernels (memory divided; occluders beyond the ghosts are missed); Own Box + Occluder Grid also lets shadow rays that leave a rank's kernels test a coarse grid of the whole fluid that every rank holds (Occluder Grid Cells). See the user guide for the error and cost of each.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OccluderGridCells" label="Occluder Grid Cells"
                         command="SetOccluderGridCells" number_of_elements="1"
                         default_values="128" panel_visibility="advanced">
        <IntRangeDomain name="range" min="8" max="1024"/>
        <Documentation>With Secondary Rays Over Ranks = Own Box + Occluder Grid: cells of the occluder grid along the longest side of the data's bounds (cubes; one byte a cell on every rank, 128: at most 2 MiB). Finer grids shadow closer to one rank's picture and need ghosts out to one cell.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="KernelCacheSize" label="Kernel Cache Size"
                         command="SetKernelCacheSize" number_of_elements="1"
                         default_values="4" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="64"/>
        <Documentation>Preprocessed inputs (time steps) kept, found again by content; each holds about 90 bytes per particle for particles in float (about 160 in double) beyond the input.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="FrameCounters" command="GetFrameCounters"
                            information_only="1" number_of_elements="15"
                            default_values="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0">
        <SimpleIdTypeInformationHelper/>
        <Documentation>Work of the last frame: primary rays, first-pass hits (offset culling), full-traversal fallbacks, kernel evaluations, samples, bisection steps, attribute interpolations, ambient occlusion rays, shadow rays, continuation rays (transparency); then the number of preprocessings so far (kernel cache misses); then this rank's share of the scene: its own kernels (centre in its box), ghost kernels (reaching into its box from outside) and the bytes it moved in the sort-last exchange, and 1 when the frame was rendered sort-last (opaque, no ambient occlusion, no shadows, over several ranks) or 0. In pvbatch --symmetric each rank reads its own; a client reads the first rank's.</Documentation>
      </IdTypeVectorProperty>
      <StringVectorProperty name="RankCounters" command="GetRankCounters" information_only="1">
        <SimpleStringInformationHelper/>
        <Documentation>Every rank's share and work of the last frame, as JSON: a list of objects with rank, sort_last, own_kernels, ghost_kernels, bytes_exchanged (sort-last exchange), primary_rays, samples and kernel_evaluations. In pvpython: json.loads(display.GetProperty("RankCounters").GetData()) after display.SMProxy.UpdatePropertyInformation().</Documentation>
      </StringVectorProperty>
    </RepresentationProxy>

    <Extension name="GeometryRepresentation">
      <Documentation>Adds the Fluid Surface representation type.</Documentation>
      <RepresentationType subproxy="FluidSurfaceRepresentation" text="Fluid Surface"/>
      <SubProxy>
        <Proxy name="FluidSurfaceRepresentation"
               proxygroup="representations" proxyname="FluidSurfaceRepresentation"/>
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
          <Exception name="Representation"/>
        </ShareProperties>
        <ExposedProperties>
          <Property name="FrameCounters"/>
          <Property name="RankCounters"/>
          <PropertyGroup label="Fluid Surface">
            <Property name="SurfaceThreshold"/>
            <Property name="SamplingStep"/>
            <Property name="BisectionSteps"/>
            <Property name="OffsetCulling"/>
            <Property name="CullingOffset"/>
            <Property name="TraversalSegment"/>
            <Property name="ScreenTileSize"/>
            <Property name="AmbientOcclusionSamples"/>
            <Property name="AmbientOcclusionDistance"/>
            <Property name="Shadows"/>
            <Property name="OpacityCutoff"/>
            <Property name="MaxLayers"/>
            <Property name="SecondaryRaysOverRanks"/>
            <Property name="OccluderGridCells"/>
            <Property name="KernelCacheSize"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fluid Surface"/>
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
    <Extension name="UnstructuredGridRepresentation">
      <Documentation>Adds the Fluid Surface representation type (unstructured grids of vertices, as legacy .vtk particle files load).</Documentation>
      <RepresentationType subproxy="FluidSurfaceRepresentation" text="Fluid Surface"/>
      <SubProxy>
        <Proxy name="FluidSurfaceRepresentation"
               proxygroup="representations" proxyname="FluidSurfaceRepresentation"/>
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
          <Exception name="Representation"/>
        </ShareProperties>
        <ExposedProperties>
          <Property name="FrameCounters"/>
          <Property name="RankCounters"/>
          <PropertyGroup label="Fluid Surface">
            <Property name="SurfaceThreshold"/>
            <Property name="SamplingStep"/>
            <Property name="BisectionSteps"/>
            <Property name="OffsetCulling"/>
            <Property name="CullingOffset"/>
            <Property name="TraversalSegment"/>
            <Property name="ScreenTileSize"/>
            <Property name="AmbientOcclusionSamples"/>
            <Property name="AmbientOcclusionDistance"/>
            <Property name="Shadows"/>
            <Property name="OpacityCutoff"/>
            <Property name="MaxLayers"/>
            <Property name="SecondaryRaysOverRanks"/>
            <Property name="OccluderGridCells"/>
            <Property name="KernelCacheSize"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Fluid Surface"/>
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
  <ProxyGroup name="misc">
    <!-- Server side only, so its information comes from the ranks that render. -->
    <Proxy name="FluidSurfaceRankCounters" class="vtkFluidSurfaceRankCounters"
           processes="renderserver|dataserver">
      <Documentation>
        Every rank's share and work of a Fluid Surface display's last frame,
        read on the server (the display's own properties are read on the
        client, which renders nothing in a client-server session).
      </Documentation>
      <ProxyProperty name="Display" command="SetDisplay">
        <Documentation>The display (representation) rendered as Fluid Surface.</Documentation>
      </ProxyProperty>
      <StringVectorProperty name="RankCounters" command="GetRankCounters" information_only="1">
        <SimpleStringInformationHelper/>
        <Documentation>JSON list, one object per rank: rank, sort_last, own_kernels, ghost_kernels, bytes_exchanged, primary_rays, samples, kernel_evaluations.</Documentation>
      </StringVectorProperty>
    </Proxy>
  </ProxyGroup>
</ServerManagerConfiguration>
