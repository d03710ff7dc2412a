<ServerManagerConfiguration>
  <ProxyGroup name="misc">
    <NullProxy name="VideoStreamToolbar" label="Video Streaming toolbar">
      <Documentation short_help="State of the GUI's Video Streaming toolbar.">
        The GUI's Video Streaming toolbar registers one of these per session
        (group "raysuite_panels", name "VideoStream"). It mirrors the stream's
        URL and takes requests from Python in the GUI: Request 1 presses Stream
        View (start), 2 releases it (stop), 3 runs one tick of the stream's
        timer (client input applied, picture pushed), 4 saves the main window
        to GrabFile. pvbatch and pvserver never create one.
      </Documentation>
      <IntVectorProperty name="Request" number_of_elements="1" default_values="0">
        <Documentation>Set to press a button; the toolbar resets it to 0 when done.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="ConnectionFile" number_of_elements="1" default_values="">
        <Documentation>Where the stream writes its tiles, servers and token for raysuite-video-client --connection-file ("" for none).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="GrabFile" number_of_elements="1" default_values="">
        <Documentation>PNG file of the main window for Request 4.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="Url" number_of_elements="1" default_values="">
        <Documentation>The browser URL with its token, as the toolbar shows it (written by the toolbar).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Streaming" number_of_elements="1" default_values="0">
        <Documentation>1 while Stream View is pressed (written by the toolbar).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="Status" number_of_elements="1" default_values="">
        <Documentation>The toolbar's last message.</Documentation>
      </StringVectorProperty>
    </NullProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
