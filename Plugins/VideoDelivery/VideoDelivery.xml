<ServerManagerConfiguration>
  <ProxyGroup name="misc">
    <Proxy name="VideoStreamServer" class="vtkVideoStreamServer" processes="renderserver|dataserver"
           label="Video Stream Server">
      <Documentation short_help="Streams a render view as H.264/HEVC to raysuite-video-client and browsers.">
        Streams the pictures of a render view, one tile per rank, to RaySuite's
        native client and to a browser page served on the same port. Use it
        through the raysuite_video Python module (stream_view). It listens on
        loopback unless Address says otherwise. Every client must present a
        token: Token, or one drawn at Start (128 random bits, see ActualToken,
        Url and ConnectionFile) unless RequireToken is off, which is allowed
        on loopback only.
      </Documentation>
      <ProxyProperty name="View" command="SetView">
        <Documentation>The render view to stream.</Documentation>
      </ProxyProperty>
      <StringVectorProperty name="Address" command="SetAddress" number_of_elements="1" default_values="127.0.0.1">
        <Documentation>Interface to listen on. Anything but loopback requires Token.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Port" command="SetPort" number_of_elements="1" default_values="0">
        <Documentation>Port of rank 0 (rank r listens on Port + r); 0 picks free ports (see ConnectionFile).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="Token" command="SetToken" number_of_elements="1" default_values="" panel_visibility="never">
        <Documentation>Secret every client must present (native: --token or --connection-file, browser: ?token=). Empty: a random one is drawn at Start (unless RequireToken is off).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="RequireToken" command="SetRequireToken" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>On: clients must present Token (or the drawn one). Off: any local process and any page in a local browser may watch and drive the view; allowed on loopback only.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="Codec" command="SetCodec" number_of_elements="1" default_values="h264">
        <StringListDomain name="list">
          <String value="h264"/>
          <String value="hevc"/>
        </StringListDomain>
        <Documentation>H.264 (every browser) or HEVC (about half the bits at equal quality).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="BitRate" command="SetBitRate" number_of_elements="1" default_values="16">
        <DoubleRangeDomain name="range" min="0.5" max="256"/>
        <Documentation>Constant bit rate target in Mb/s at FrameRate (16 Mb/s at 60 Hz: SSIM about 0.99 at 1080p).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="FrameRate" command="SetFrameRate" number_of_elements="1" default_values="60">
        <IntRangeDomain name="range" min="1" max="240"/>
        <Documentation>Nominal frame rate: the rate control budgets BitRate / FrameRate bits per frame.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="Preset" command="SetPreset" number_of_elements="1" default_values="ultrafast">
        <Documentation>Software encoder preset (ultrafast ... veryslow); NVENC maps it to p1 ... p7.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="Encoder" command="SetEncoder" number_of_elements="1" default_values="">
        <Documentation>FFmpeg encoder to use (h264_nvenc, libx264, ...). Empty: the first that opens of NVENC, VAAPI, QSV, software.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WebRoot" command="SetWebRoot" number_of_elements="1" default_values="" panel_visibility="never">
        <Documentation>Folder of the browser page; empty: the one built with the plugin.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="TilePerRank" command="SetTilePerRank" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Each rank streams its own tile (a native client connects to all); off: rank 0 streams the whole view.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BalanceTiles" command="SetBalanceTiles" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>With a tile per rank: move the tile borders until every rank's encoder takes the same time per frame (thesis 6.5.3: row heights, then the columns of each row, every 15 pushes; the best tiling is kept).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CompositorTiles" command="SetCompositorTiles" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>With a tile per rank over several ranks: the compositor (IceT) composites each rank's tile straight onto that rank, which grabs and encodes only it (no rank receives the whole frame). Where it cannot, the stream warns once and rank 0 broadcasts the whole frame to every rank, as with this off.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="DelayMs" command="SetDelayMs" number_of_elements="1" default_values="0">
        <Documentation>Simulated network delay per frame (thesis 6.5.2); 0: off, no cost.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="JitterMs" command="SetJitterMs" number_of_elements="1" default_values="0">
        <Documentation>Uniform jitter around DelayMs.</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="ConnectionFile" command="SetConnectionFile" number_of_elements="1" default_values="">
        <Documentation>Rank 0 writes the servers' addresses, the token and the page's URL here (JSON, readable by its owner only) when started; raysuite-video-client --connection-file reads it.</Documentation>
      </StringVectorProperty>
      <Property name="Start" command="Start"/>
      <Property name="Stop" command="Stop"/>
      <Property name="Push" command="Push"/>
      <Property name="TakeInteraction" command="TakeInteraction"/>
      <DoubleVectorProperty name="Interaction" command="GetInteraction" information_only="1"
                            number_of_elements="6" default_values="0 0 0 0 1 0">
        <SimpleDoubleInformationHelper/>
        <Documentation>Camera moves asked for by the clients since the last TakeInteraction: azimuth, elevation (degrees), pan x, pan y (view fractions), zoom factor, number of input events.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ActualPort" command="GetActualPort" information_only="1" number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper/>
      </IntVectorProperty>
      <StringVectorProperty name="ActualToken" command="GetActualToken" information_only="1" number_of_elements="1" default_values="">
        <SimpleStringInformationHelper/>
        <Documentation>The token clients must present (Token or the drawn one; empty when opted out or not started).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="Url" command="GetUrl" information_only="1" number_of_elements="1" default_values="">
        <SimpleStringInformationHelper/>
        <Documentation>Rank 0's browser page, with ?token= when there is one.</Documentation>
      </StringVectorProperty>
      <IdTypeVectorProperty name="Counters" command="GetCounters" information_only="1"
                            number_of_elements="6" default_values="0 0 0 0 0 0">
        <SimpleIdTypeInformationHelper/>
        <Documentation>Frames pushed, encoded, unchanged (not encoded), dropped (a client was behind), bytes sent, clients; totals over ranks.</Documentation>
      </IdTypeVectorProperty>
      <StringVectorProperty name="EncoderName" command="GetEncoderName" information_only="1" number_of_elements="1" default_values="">
        <SimpleStringInformationHelper/>
      </StringVectorProperty>
      <StringVectorProperty name="RankCounters" command="GetRankCounters" information_only="1" number_of_elements="1" default_values="[]">
        <SimpleStringInformationHelper/>
        <Documentation>Each rank's delivery counters as of the last Push (JSON, one object per rank): tile, tiled_frames, broadcast_frames, pixels_from_compositor, picture_bytes_received, compositor_bytes_sent, frames_encoded, encode_ns, peak_resident_bytes.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="TileLayout" command="GetTileLayout" information_only="1" number_of_elements="1" default_values="">
        <SimpleStringInformationHelper/>
        <Documentation>The tiles streamed now: "x y width height" per rank, ";" between them.</Documentation>
      </StringVectorProperty>
    </Proxy>
  </ProxyGroup>
  <ProxyGroup name="views">
    <RenderViewProxy name="VideoRenderView" class="vtkVideoRenderView" label="Render View (Video Delivery)"
                     processes="client|renderserver|dataserver"
                     base_proxygroup="views" base_proxyname="RenderView">
      <Documentation short_help="A render view delivered from the server as H.264/HEVC video.">
        A render view whose remote-rendered images come to the client as
        video: lossy H.264/HEVC while you interact (at the interactive image
        reduction), a lossless LZ4 frame when you stop. At 16 Mb/s a 1080p
        view needs about 20 times fewer bytes per frame than ParaView's
        default LZ4 compressor, at SSIM 0.99 (Documentation/VideoDelivery.md).
      </Documentation>
      <StringVectorProperty name="CompressorConfig" command="ConfigureCompressor" override="1"
                            number_of_elements="1" default_values="vtkVideoImageCompressor 0 h264 16 ultrafast"
                            panel_visibility="never">
        <Documentation>The video compressor (not linked to the settings' compressor).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="VideoCodec" command="SetVideoCodec" number_of_elements="1" default_values="h264">
        <StringListDomain name="list">
          <String value="h264"/>
          <String value="hevc"/>
        </StringListDomain>
        <Documentation>Codec of interactive frames: H.264, or HEVC (about half the bits at equal quality, slower in software).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="VideoBitRate" command="SetVideoBitRate" number_of_elements="1" default_values="16">
        <DoubleRangeDomain name="range" min="0.5" max="256"/>
        <Documentation>Target bit rate of interactive frames, Mb/s at 60 frames/s.</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="VideoPreset" command="SetVideoPreset" number_of_elements="1" default_values="ultrafast">
        <Documentation>Encoder preset: ultrafast (lowest latency) ... veryslow (fewest bits); NVENC maps it to p1..p7.</Documentation>
      </StringVectorProperty>
      <IdTypeVectorProperty name="VideoFrameCounters" command="GetVideoFrameCounters" information_only="1"
                            number_of_elements="5" default_values="0 0 0 0 0">
        <SimpleIdTypeInformationHelper/>
        <Documentation>On the client: video frames decoded, lossless frames, key frames, bytes received, last decode time (microseconds).</Documentation>
      </IdTypeVectorProperty>
      <StringVectorProperty name="VideoCodecInUse" command="GetVideoCodecInUse" information_only="1"
                            number_of_elements="1" default_values="">
        <SimpleStringInformationHelper/>
      </StringVectorProperty>
    </RenderViewProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
