<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="ContourTreeSegmentation"
                 class="vtkContourTreeSegmentation"
                 label="Contour Tree Segmentation">
      <Documentation
        short_help="Contour tree, branch decomposition and simplification of an image's scalars."
        long_help="Segments a volume into the branches of the contour tree of its point scalars, simplified to the most persistent (or largest) branches.">
        RaySuite ContourTreeDepthImages (thesis section 4.4). The contour tree of
        the piecewise-linear interpolant on the Freudenthal triangulation of the
        grid (ties broken by vertex index) is computed by join and split sweeps
        and merged; its branch decomposition follows the subtree height rule of
        VTK-m. Branches are then kept by persistence or volume: at most Maximum
        Branches, none below the thresholds, optionally only those meeting a value
        range; a discarded branch takes its children with it and hands its
        vertices to the nearest kept ancestor. Output 0 is the image with the
        point arrays BranchId (simplified), UnsimplifiedBranchId and ArcId;
        output 1 a table of all branches; output 2 the tree as polydata
        (critical points and superarcs) to show in the same view.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>A volume (image data) with a one-component point scalar array.</Documentation>
      </InputProperty>
      <StringVectorProperty name="Scalars"
                            command="SetInputArrayToProcess"
                            number_of_elements="5"
                            element_types="0 0 0 0 2"
                            animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point scalars to segment (any numeric type).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="MaximumBranches" label="Maximum Branches"
                         command="SetMaximumBranches" number_of_elements="1" default_values="256">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Branches kept at most, the root included (thesis: 256, so branch ids fit one byte). 0 keeps all.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SortBy" label="Sort By"
                         command="SetSortBy" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Persistence"/>
          <Entry value="1" text="Volume"/>
        </EnumerationDomain>
        <Documentation>Which branches are kept first: the most persistent (|extremum - saddle|) or the largest (vertices of the branch and its descendants). Equal keys keep the shallower branch first.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="PersistenceThreshold" label="Persistence Threshold"
                            command="SetPersistenceThreshold" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Branches less persistent than this are discarded; in scalar units or as a fraction of the scalar range, as Persistence Threshold Mode says.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PersistenceThresholdMode" label="Persistence Threshold Mode"
                         command="SetPersistenceThresholdMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Absolute"/>
          <Entry value="1" text="Relative to Range"/>
        </EnumerationDomain>
        <Documentation>Absolute: the threshold is in scalar units. Relative to Range: it is a fraction (0..1) of the scalar range.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="VolumeThreshold" label="Volume Threshold"
                            command="SetVolumeThreshold" number_of_elements="1" default_values="0">
        <Documentation>Branches with fewer vertices (with their descendants) are discarded.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="SelectValueRange" label="Select Value Range"
                         command="SetSelectValueRange" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Keep only branches whose saddle-to-extremum value range meets Value Range.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ValueRange" label="Value Range"
                            command="SetValueRange" number_of_elements="2" default_values="0 1">
        <ArrayRangeDomain name="range">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
            <Property name="Scalars" function="ArraySelection"/>
          </RequiredProperties>
        </ArrayRangeDomain>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="SelectValueRange" value="1"/>
        </Hints>
        <Documentation>The value range branches must meet when Select Value Range is on.</Documentation>
      </DoubleVectorProperty>
      <OutputPort name="Segmentation" index="0"/>
      <OutputPort name="Branches" index="1"/>
      <OutputPort name="Contour Tree" index="2"/>
      <Hints>
        <ShowInMenu category="RaySuite"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="writers">
    <WriterProxy name="ContourTreeDepthImageWriter"
                 class="vtkContourTreeDepthImageWriter"
                 label="Contour Tree Depth Image"
                 supports_parallel="1">
      <Documentation short_help="Layered depth images of a contour tree segmentation, in one HDF5 bundle (.ctdi).">
        Renders the segmentation (the image output of Contour Tree Segmentation)
        into layered depth images (thesis 4.5): every pixel's ray is traversed
        voxel by voxel, voxels whose corners share a branch are taken whole, the
        others sampled, and every change of branch along the ray is a fragment
        with its depth, branch, normal and optionally the scalar value. The
        bundle (plain HDF5, see Documentation/LdiBundleFormat.md) holds the kept
        branches, the cameras and the fragments in compressed-row form; a
        Cinema Spec D data.csv is written next to it. Open it with the LDI Reader.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Documentation>The image output (port 0) of Contour Tree Segmentation.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1">
        <FileListDomain name="files"/>
        <Documentation>The bundle to write (.ctdi).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="CameraMode" label="Camera Mode" command="SetCameraMode"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Fit to Volume"/>
          <Entry value="1" text="Given Camera"/>
          <Entry value="2" text="Orbit"/>
        </EnumerationDomain>
        <Documentation>Fit to Volume: ParaView's Reset Camera view (looking down -z, up +y). Given Camera: the Camera properties (pvpython: copy them from the view, e.g. CameraPosition=view.CameraPosition). Orbit: Orbit Cameras views around the given camera's focal point, about its view up.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CameraPosition" command="SetCameraPosition" number_of_elements="3" default_values="0 0 1">
        <Documentation>Camera position (Given Camera, Orbit).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CameraFocalPoint" command="SetCameraFocalPoint" number_of_elements="3" default_values="0 0 0">
        <Documentation>Camera focal point (Given Camera, Orbit).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CameraViewUp" command="SetCameraViewUp" number_of_elements="3" default_values="0 1 0">
        <Documentation>Camera view up (Given Camera, Orbit: the orbit's axis).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CameraViewAngle" command="SetCameraViewAngle" number_of_elements="1" default_values="30">
        <DoubleRangeDomain name="range" min="0.1" max="179"/>
        <Documentation>Vertical view angle in degrees (perspective).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="CameraParallelProjection" command="SetCameraParallelProjection" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Parallel instead of perspective projection.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CameraParallelScale" command="SetCameraParallelScale" number_of_elements="1" default_values="1">
        <Documentation>Half the view height in world units (parallel projection, Given Camera and Orbit).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="OrbitCameras" label="Orbit Cameras" command="SetOrbitCameras" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="1" max="360"/>
        <Documentation>Views of an orbit, evenly spaced in angle.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="2" default_values="1920 1080">
        <IntRangeDomain name="range" min="1 1"/>
        <Documentation>Width and height of every view in pixels.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaximumLayers" label="Maximum Layers" command="SetMaximumLayers" number_of_elements="1" default_values="64">
        <IntRangeDomain name="range" min="1" max="65535"/>
        <Documentation>Fragments per pixel at most (front to back).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SubCellStep" label="Sub-Cell Step" command="SetSubCellStep" number_of_elements="1" default_values="0.25">
        <DoubleRangeDomain name="range" min="0.001" max="1"/>
        <Documentation>Sampling step inside voxels whose corners lie in different branches, in voxels: smaller places fragments more exactly and costs more time (see Documentation/ContourTreeDepthImages.md).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="StoreScalars" label="Store Scalars" command="SetStoreScalars" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Also store the scalar value at every fragment.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FloatDepth" label="Float Depth" command="SetFloatDepth" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Store depth as float32 instead of 16-bit fixed point over [near, far] (larger, exact).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="DeflateLevel" label="Deflate Level" command="SetDeflateLevel" number_of_elements="1" default_values="6">
        <IntRangeDomain name="range" min="0" max="9"/>
        <Documentation>zlib compression level of the datasets (thesis: 6).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="WriteAllTimeSteps" label="Write All Time Steps" command="SetWriteAllTimeSteps" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Write every time step of the input into the one bundle (else the current one).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="WriteCinemaIndex" label="Write Cinema Index" command="SetWriteCinemaIndex" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Write a Cinema Spec D data.csv next to the bundle.</Documentation>
      </IntVectorProperty>
      <Hints>
        <WriterFactory extensions="ctdi" file_description="RaySuite Contour Tree Depth Images"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
