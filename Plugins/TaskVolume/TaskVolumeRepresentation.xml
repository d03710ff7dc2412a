<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="TaskVolumeRepresentation"
                         class="vtkTaskVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="UniformGridVolumeRepresentation">
      <Documentation>
        Task Volume: task-based volume rendering of image data (thesis 5.3).
        The volume is cut into blocks and the image into tiles; one render
        task per visible, non-empty block and tile, nearest blocks first; per
        tile the block images composite along a binary tree in visibility
        order; tiles whose front part is opaque cancel the blocks behind.
        Colour, opacity, range, shading and the array come from the display.
      </Documentation>
      <IntVectorProperty name="BlockSize" label="Block Size" command="SetBlockSize"
                         number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="4096"/>
        <Documentation>Cells per block edge: smaller blocks skip more empty space and cull more, larger ones cost fewer tasks and fewer ray set-ups (Documentation/TaskVolume.md). 0 (the default): automatic, per frame the largest of 32, 64 and 128 whose non-empty blocks hold at most a quarter more of the volume than those of 32 under the current transfer function (dense volumes render faster in large blocks, sparse ones in small). Offline, the brick file's brick size is used.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TileSize" label="Tile Size" command="SetTileSize"
                         number_of_elements="1" default_values="64">
        <IntRangeDomain name="range" min="1" max="8192"/>
        <Documentation>Pixels per tile edge.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SampleDistance" label="Sample Distance" command="SetSampleDistance"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>World units between samples along a ray (0: the smallest voxel spacing). Samples lie on one lattice along each ray across blocks, so block borders leave no seams.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SkipEmptyBlocks" label="Skip Empty Blocks" command="SetSkipEmptyBlocks"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Blocks whose value range is fully transparent are not rendered.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OpacityCulling" label="Opacity Culling" command="SetOpacityCulling"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Once a tile's front part is opaque, the render tasks behind it are cancelled.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PriorityScheduling" label="Priority Scheduling" command="SetPriorityScheduling"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Pending render tasks nearest the camera run first (helps opacity culling).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="EarlyTermination" label="Early Termination" command="SetEarlyTermination"
                            number_of_elements="1" default_values="0.996" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.5" max="1"/>
        <Documentation>A ray stops at this accumulated opacity, across blocks (and a tile's blocks behind are cancelled once its front part reaches it everywhere); 1: never. The default, 0.996 (1 - 1/255), stops once what lies behind can change a pixel by less than one 8-bit level; 0.99 is 8% faster on a dense volume and 15% further from the converged picture (Documentation/TaskVolume.md).</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="TraceFile" label="Trace File" command="SetTraceFile"
                            number_of_elements="1" default_values="" panel_visibility="advanced">
        <Documentation>When set, each frame writes a Chrome trace (chrome://tracing, Perfetto) of every render and composite task per thread to this file.</Documentation>
      </StringVectorProperty>
      <IdTypeVectorProperty name="FrameCounters" command="GetFrameCounters"
                            information_only="1" number_of_elements="10" default_values="0 0 0 0 0 0 0 0 0 0">
        <SimpleIdTypeInformationHelper/>
        <Documentation>Work of the last frame: blocks visible, blocks skipped empty, render tasks run, render tasks cancelled, samples, gradient evaluations, composite steps, bytes sent between ranks, bricks read and bytes read (offline) (totals over the ranks).</Documentation>
      </IdTypeVectorProperty>
    </RepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <Documentation>Adds the Task Volume representation type.</Documentation>
      <RepresentationType subproxy="TaskVolumeRepresentation" text="Task Volume"/>
      <SubProxy>
        <Proxy name="TaskVolumeRepresentation"
               proxygroup="representations" proxyname="TaskVolumeRepresentation"/>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
        </ShareProperties>
        <ExposedProperties>
          <Property name="FrameCounters"/>
          <PropertyGroup label="Task Volume">
            <Property name="BlockSize"/>
            <Property name="TileSize"/>
            <Property name="SampleDistance"/>
            <Property name="SkipEmptyBlocks"/>
            <Property name="OpacityCulling"/>
            <Property name="PriorityScheduling"/>
            <Property name="EarlyTermination"/>
            <Property name="TraceFile"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Task Volume"/>
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>

  <ProxyGroup name="sources">
    <SourceProxy name="TaskVolumeBrickReader" class="vtkTaskVolumeBrickReader" label="Task Volume Brick Reader">
      <Documentation short_help="Opens a Task Volume brick file (.tvb) for offline rendering.">
        Opens a brick file written by the Task Volume Bricks writer. The output
        is a preview (the volume at the bricks' corners, same bounds and array
        name); shown as Task Volume, the full-resolution bricks are read while
        rendering, only the visible non-empty ones, each by an I/O task that
        overlaps the render tasks (thesis 5.5.2). Set the colour map range to
        Value Range for the volume's own range, and the display's Scalar
        Opacity Unit Distance to the volume's spacing (ParaView's default is
        the preview's cell, a whole brick).
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>The brick file (.tvb).</Documentation>
      </StringVectorProperty>
      <!-- Not "never" shown: then Python names them (bricks.ValueRange, as the guide's recipe). -->
      <DoubleVectorProperty name="ValueRange" label="Value Range" command="GetValueRange"
                            information_only="1" number_of_elements="2" default_values="0 1"
                            panel_visibility="advanced">
        <SimpleDoubleInformationHelper/>
        <Documentation>Finite range of the whole volume's values (NaN and infinite voxels excluded).</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="NonFiniteValues" label="Non-Finite Values" command="GetNonFiniteValues"
                            information_only="1" number_of_elements="1" default_values="-1"
                            panel_visibility="advanced">
        <SimpleIdTypeInformationHelper/>
        <Documentation>NaN and infinite voxels of the whole volume (-1: a file written before they were counted).</Documentation>
      </IdTypeVectorProperty>
      <Hints>
        <ReaderFactory extensions="tvb" file_description="RaySuite Task Volume Bricks"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="writers">
    <WriterProxy name="TaskVolumeBrickWriter" class="vtkTaskVolumeBrickWriter" label="Task Volume Bricks"
                 supports_parallel="0">
      <Documentation short_help="Image point scalars as bricks for offline Task Volume rendering (.tvb).">
        Writes the image's point scalars as bricks of Brick Size cells, each with
        its far vertex layer, one HDF5 chunk per brick, with every brick's value
        range (so empty bricks are never read) and a preview. Open the file with
        the Task Volume Brick Reader.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>Image data with point scalars.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1">
        <FileListDomain name="files"/>
        <Documentation>The brick file to write (.tvb).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array to write.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="BrickSize" label="Brick Size" command="SetBrickSize" number_of_elements="1" default_values="32">
        <IntRangeDomain name="range" min="1" max="4096"/>
        <Documentation>Cells per brick edge: the block size of offline rendering.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Compress" command="SetCompress" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Shuffle + deflate each brick: smaller file, slower reads.</Documentation>
      </IntVectorProperty>
      <Hints>
        <WriterFactory extensions="tvb" file_description="RaySuite Task Volume Bricks"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>

  <ProxyGroup name="misc">
    <!-- Server side only, so its information comes from the ranks that render. -->
    <Proxy name="TaskVolumeFrameCounters" class="vtkTaskVolumeFrameCounters"
           processes="renderserver|dataserver">
      <Documentation>
        The last frame's work of a Task Volume display, read on the server
        (the display's own FrameCounters are read on the client, which
        renders nothing in a client-server session).
      </Documentation>
      <ProxyProperty name="Display" command="SetDisplay">
        <Documentation>The display (representation) rendered as Task Volume.</Documentation>
      </ProxyProperty>
      <IdTypeVectorProperty name="FrameCounters" command="GetFrameCounters"
                            information_only="1" number_of_elements="10" default_values="0 0 0 0 0 0 0 0 0 0">
        <SimpleIdTypeInformationHelper/>
        <Documentation>Blocks visible, blocks skipped empty, render tasks run, render tasks cancelled, samples, gradient evaluations, composite steps, bytes sent between ranks, bricks read and bytes read (offline) (totals over the ranks).</Documentation>
      </IdTypeVectorProperty>
    </Proxy>
  </ProxyGroup>
</ServerManagerConfiguration>
